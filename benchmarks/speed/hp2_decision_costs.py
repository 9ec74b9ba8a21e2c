"""What a decision costs outside the search, for the exact belief (HP²) and particles, in one process.

Prints the targets of the compiled-belief work as measured ratios and costs (not timed tests):

1. **Belief work per decision at 0.05 s** on the SeaGrid strait and Grid5-hard, in the episode harness at equal total
   time (``eval.equal_total_time``: the real belief update is charged to the next decision): the mean update and
   root-sampling (mixture table) milliseconds per decision, and simulations per decision, of HP² and BAMCP-PF
   M = 500 on the same seeds, interleaved seed by seed.  Targets: HP²'s update + sampling <= 1 ms; HP²'s
   simulations >= 0.9x BAMCP-PF M = 500's.
2. **A root sample's share of a simulation** on the strait: the kernel draws each simulation's θ from the belief's
   mixture table (hybridsa/planners/search/compiled/root.py).  The same search runs alternately with the posterior's table
   and with a one-point table at its mean (a draw that costs nothing); the share is the extra time per simulation
   over the time per simulation.  Target: < 5 %.
3. **The fixed cost of a decision at 1 simulation** on Tiger and the particle UAV (``uav_continuous_wide6``): in the
   harness as the eval runs it (a new planner per episode, ``experiment=tiger 'planner.budget=[1]'``); a bare
   ``plan`` on one planner after ``reset`` (median); and a new planner's first plan against its next three (the
   harness builds a planner per episode, and the Python work between decisions leaves the caches cold).  Targets:
   <= 25 µs (Tiger), <= 50 µs (particles).

    python benchmarks/speed/hp2_decision_costs.py            # ~4 min; writes benchmarks/results/hp2_decision_costs.txt
    python benchmarks/speed/hp2_decision_costs.py --quick    # fewer episodes and repetitions
"""

from __future__ import annotations

import argparse
import datetime
import os
import statistics
import subprocess
import time
from pathlib import Path

import numpy as np

from hybridsa.experiments.repo import BENCHMARK_RESULTS

RESULTS = BENCHMARK_RESULTS


def _rows(experiment: str, names: tuple[str, ...], overrides: tuple[str, ...] = ()):
    """``{name: (root config, planner config, first budget)}`` of an experiment's rows."""
    from hybridsa.experiments.grid import grid_points, planner_rows
    from hybridsa.experiments.smoke import compose_experiment

    cfg = compose_experiment(experiment, overrides)
    out = {}
    for _, root, _ in grid_points(cfg):
        for _, pcfg, budgets in planner_rows(root):
            if pcfg.name in names:
                out[pcfg.name] = (root, pcfg, budgets[0])
    missing = set(names) - set(out)
    if missing:
        raise KeyError(f"{experiment} has no rows {sorted(missing)}")
    return out


def belief_costs(experiment: str, episodes: int, log) -> dict:
    """Part 1 on one experiment: per-decision update/sampling ms and simulations, HP² and BAMCP-PF M = 500."""
    from hybridsa.experiments.run import episode_row

    names = ("hp2", "bamcp_pf_thesis_M500")
    rows = _rows(experiment, names)
    for name in names:  # compile / load every kernel first, outside the measurement
        root, pcfg, budget = rows[name]
        episode_row(experiment, root, pcfg, budget, {}, 10_000)
    got = {n: [] for n in names}
    for seed in range(episodes):
        for name in names:  # interleaved: both rows see the same machine load
            root, pcfg, budget = rows[name]
            got[name].append(episode_row(experiment, root, pcfg, budget, {}, seed))
    out = {}
    for name, eps in got.items():
        upd = statistics.mean(float(r["update_seconds"]) for r in eps) * 1e3
        smp = statistics.mean(float(r["sampling_seconds"]) for r in eps) * 1e3
        sims = statistics.mean(float(r["simulations"]) for r in eps)
        out[name] = {"update_ms": upd, "sampling_ms": smp, "sims": sims, "episodes": len(eps)}
        log(f"  {name:20s} update {upd:6.3f} ms  sampling {smp:6.3f} ms  simulations/decision {sims:9.0f}")
    hp2, pf = out["hp2"], out["bamcp_pf_thesis_M500"]
    out["hp2_belief_ms"] = hp2["update_ms"] + hp2["sampling_ms"]
    out["sims_ratio"] = hp2["sims"] / pf["sims"]
    log(
        f"  HP² update + sampling {out['hp2_belief_ms']:.3f} ms per decision (target <= 1 ms: "
        f"{'met' if out['hp2_belief_ms'] <= 1.0 else 'missed'}); HP²/PF-500 simulations {out['sims_ratio']:.3f} "
        f"(target >= 0.9: {'met' if out['sims_ratio'] >= 0.9 else 'missed'})"
    )
    return out


def draw_share(reps: int, sims: int, log) -> dict:
    """Part 2: the extra time per simulation of a posterior draw over a free one, on the strait."""
    from hydra.utils import instantiate

    from hybridsa.beliefs.mixture_table import particle_table
    from hybridsa.planners.search.compiled import CompiledMCTS
    from hybridsa.planners.search.compiled.rng import new_state
    from hybridsa.planners.search.compiled.root import draw_many

    root, pcfg, _ = _rows("ch5_seagrid_strait", ("hp2",))["hp2"]
    problem = instantiate(root.domain.factory)
    belief = problem.prior
    s = problem.initial_state
    rng = np.random.default_rng(0)
    for _ in range(6):  # a posterior a few steps in: a mixture of degree up to the cap in every group
        a = problem.model.actions(s)[0]
        probs = problem.model.outcome_probs(s, a, belief.mean())
        s2 = int(rng.choice(list(probs), p=np.array(list(probs.values())) / sum(probs.values())))
        belief = belief.update(s, a, s2)
        s = s2
    table = belief.lower_root()
    point = particle_table(belief.mean()[None, :], np.ones(1))

    class _Fixed:
        """A belief whose mixture table is given (the posterior's, or a point)."""

        def __init__(self, t):
            self.t = t

        def lower_root(self):
            return self.t

    from hybridsa.runs.build_planner import build_planner

    pl = build_planner(pcfg, problem, seed=1)
    assert isinstance(pl, CompiledMCTS), type(pl)
    timings = {"posterior": [], "point": []}
    for which, t in (("posterior", table), ("point", point)):
        pl.plan(s, _Fixed(t), 200)  # load
    for _ in range(reps):
        for which, t in (("posterior", table), ("point", point)):
            pl.reset()
            t0 = time.perf_counter()
            pl.plan(s, _Fixed(t), sims)
            timings[which].append((time.perf_counter() - t0) / sims)
    per_sim = statistics.median(timings["posterior"])
    free = statistics.median(timings["point"])
    n = 200_000
    draw_many(table, 10, belief.dim, new_state(1))
    t0 = time.perf_counter()
    draw_many(table, n, belief.dim, new_state(2))
    per_draw = (time.perf_counter() - t0) / n
    share = (per_sim - free) / per_sim
    log(
        f"  simulation {per_sim * 1e6:.3f} µs with the posterior's draws, {free * 1e6:.3f} µs with a free one; "
        f"a draw alone {per_draw * 1e6:.3f} µs ({table.seg.shape[0] - 1} groups, {len(table.cum)} components); "
        f"share {100 * share:.1f} % (target < 5 %: {'met' if share < 0.05 else 'missed'})"
    )
    return {"per_sim_us": per_sim * 1e6, "free_sim_us": free * 1e6, "per_draw_us": per_draw * 1e6, "share": share}


def fixed_cost(experiment: str, row: str, episodes: int, loops: int, log) -> dict:
    """Part 3 on one row: the harness's mean decision time at 1 simulation, and a bare plan loop."""
    from hydra.utils import instantiate

    from hybridsa.experiments.run import episode_row
    from hybridsa.runs.build_planner import build_planner, planner_belief

    root, pcfg, _ = _rows(experiment, (row,))[row]
    episode_row(experiment, root, pcfg, 1, {}, 10_000)
    eps = [episode_row(experiment, root, pcfg, 1, {}, i) for i in range(episodes)]
    harness = statistics.mean(float(r["mean_decision_seconds"]) for r in eps) * 1e6
    problem = instantiate(root.domain.factory)
    pl = build_planner(pcfg, problem, seed=1)
    belief = problem.prior if pcfg.belief is None else planner_belief(pcfg, problem, seed=2)
    s = problem.initial_state
    samples = []
    for _ in range(loops):  # a fresh tree each time (reset, untimed): a 1-simulation search from the root
        pl.reset()
        t0 = time.perf_counter()
        pl.plan(s, belief, 1)
        samples.append((time.perf_counter() - t0) * 1e6)
    bare = statistics.median(samples)
    # the first decision after a planner is built, against the later ones (the harness builds one per episode)
    first, later = [], []
    for i in range(episodes):
        p2 = build_planner(pcfg, problem, seed=i)
        p2.reset()
        for k in range(4):
            t0 = time.perf_counter()
            p2.plan(s, belief, 1)
            (first if k == 0 else later).append((time.perf_counter() - t0) * 1e6)
    log(
        f"  {experiment}/{row}: harness {harness:.1f} µs per decision; bare plan loop {bare:.1f} µs; a new planner's "
        f"first plan {statistics.median(first):.1f} µs, its next three {statistics.median(later):.1f} µs"
    )
    return {
        "harness_us": harness,
        "bare_us": bare,
        "first_plan_us": statistics.median(first),
        "later_plans_us": statistics.median(later),
    }


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=str(RESULTS / "hp2_decision_costs.txt"))
    args = ap.parse_args(argv)
    episodes, reps, loops = (2, 3, 2000) if args.quick else (8, 9, 20000)
    lines: list[str] = []

    def log(msg: str) -> None:
        print(msg, flush=True)
        lines.append(msg)

    commit = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, check=True
    ).stdout.strip()
    dirty = subprocess.run(
        ["git", "status", "--porcelain", "--untracked-files=no"], capture_output=True, text=True, check=True
    )
    log(f"# python benchmarks/speed/hp2_decision_costs.py{' --quick' if args.quick else ''}")
    log(
        f"# commit {commit}{' + uncommitted changes' if dirty.stdout.strip() else ''}, "
        f"{datetime.datetime.now(datetime.UTC):%Y-%m-%d %H:%M} UTC, load average "
        + " ".join(f"{x:.2f}" for x in os.getloadavg())
        + f" ({os.cpu_count()} CPUs)"
    )
    out: dict = {}
    for exp in ("ch5_seagrid_strait", "ch5_grid5_hard"):
        log(f"1. belief work per decision at 0.05 s, {exp}, {episodes} episodes per row, interleaved")
        out[exp] = belief_costs(exp, episodes, log)
    log("2. a root sample's share of a simulation (the strait, 20000 simulations, alternating)")
    out["draw"] = draw_share(reps, 20_000, log)
    log("3. fixed cost of a decision at 1 simulation")
    out["tiger"] = fixed_cost("tiger", "pomcp", 4 * episodes, loops, log)
    out["uav"] = fixed_cost("hundredth_uav_continuous_wide6_references", "pomcp_100x", 4 * episodes, loops, log)
    log("# load average at the end " + " ".join(f"{x:.2f}" for x in os.getloadavg()))
    Path(args.out).write_text("\n".join(lines) + "\n")
    print(f"wrote {args.out}")
    return out


if __name__ == "__main__":
    main()
