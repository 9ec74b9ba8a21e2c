"""Throughput of the MCTS engine on every configured domain and belief type, in one process.

For each ``conf/domain/*.yaml`` (or ``--domains``) and each belief the domain supports (its exact
prior; for HP²-MDP domains also BAMCP-G / BAMCP-PF particles), it reports:

* simulations per second of a fresh search from the start state (median of ``--reps``);
* peak traced memory per tree node (tracemalloc, so it counts Python objects: the tree lists,
  node beliefs, rollout buffers);
* time per real belief update along a random trajectory;
* the overshoot of a seconds budget (how far past the deadline the search returned);
* the compiled back end (hybridsa/planners/search/compiled/) on the same search where the model lowers:
  its simulations per second (median of ``--reps``, after one untimed call that loads the
  kernel), the ratio to the Python engine and its overshoot; "n/a" where it does not lower.
  Its first-call costs (cold compile, load from numba's cache) are measured once, in fresh
  processes, by benchmarks/speed/compile_time.py, since every domain shares the one kernel.

The Ch.7 joint models (seq_*, nav_fixed*) lower by enumeration (hybridsa/models/joint_lowering.py) and get
compiled rows; nav_grid with 4 robots is refused and says so. Each robot's bid search and joint BAMCP at the
seed's 1.5e5 simulations are in benchmarks/speed/ch7_compiled.py.

Ratios against Tiger in the same process are printed so that runs on different machines
compare.  The pomdp_py peer ratio comes from ``benchmarks/peers/peer_pomdp_py.py --episodes 0``.

    python benchmarks/speed/throughput.py                       # all domains
    python benchmarks/speed/throughput.py --domains tiger uav   # some
"""

from __future__ import annotations

import argparse
import random
import statistics
import time
import tracemalloc

import numpy as np

from hybridsa.experiments.config import register_configs
from hybridsa.experiments.repo import CONF_DIR, load_problem
from hybridsa.planners.search.compiled import CompiledMCTS, can_compile
from hybridsa.planners.search.mcts import MCTS, MCTSSettings
from hybridsa.types import Budget, ImpossibleObservation


def beliefs_of(problem) -> dict:
    """``{label: (planning problem, belief)}``: the prior, particles for HP²-MDPs, and for the
    continuous UAV also its BA-MOMDP (seed Ch.6; the planner config ba_momdp.yaml)."""
    from dataclasses import replace

    out = {type(problem.prior).__name__: (problem, problem.prior)}
    model = problem.model
    if hasattr(model, "particle_belief") and hasattr(model, "exact_belief"):  # HP²-MDPs
        out["WeightedParticles(M=100)"] = (problem, model.particle_belief("weighted", 100, seed=0))
        out["ParticleFilter(M=100)"] = (problem, model.particle_belief("filter", 100, seed=0))
    if problem.name.startswith("uav_continuous") or "n_t" in problem.info:
        from hybridsa.domains.uav_continuous import make_uav_ba_momdp

        ba = make_uav_ba_momdp(problem)
        out["BA-MOMDP BAMOMDPBelief"] = (replace(problem, model=ba, prior=ba.belief()), ba.belief())
    return out


def search_speed(problem, belief, sims: int, reps: int, depth: int) -> tuple[float, float, int]:
    speeds, per_node = [], []
    for rep in range(reps):
        planner = MCTS(problem.model, MCTSSettings(max_depth=depth, exploration=1.0, seed=rep))
        tracemalloc.start()
        res = planner.plan(problem.initial_state, belief, sims)
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        # tracemalloc slows Python down: time a second, untraced search for the speed.
        planner = MCTS(problem.model, MCTSSettings(max_depth=depth, exploration=1.0, seed=rep))
        res = planner.plan(problem.initial_state, belief, sims)
        speeds.append(res.simulations / res.seconds)
        per_node.append(peak / max(planner.num_nodes, 1))
    return statistics.median(speeds), statistics.median(per_node), planner.num_nodes


def compiled_speed(problem, belief, sims: int, reps: int, depth: int) -> tuple[float, float] | None:
    """Median sims/s of the compiled engine and its overshoot of a 0.05 s budget (ms), or None."""
    if not can_compile(problem.model):
        return None
    settings = MCTSSettings(max_depth=depth, exploration=1.0)
    CompiledMCTS(problem.model, settings).plan(problem.initial_state, belief, 10)  # load the kernel
    speeds = []
    for rep in range(reps):
        planner = CompiledMCTS(problem.model, MCTSSettings(max_depth=depth, exploration=1.0, seed=rep))
        res = planner.plan(problem.initial_state, belief, sims)
        speeds.append(res.simulations / res.seconds)
    res = CompiledMCTS(problem.model, settings).plan(problem.initial_state, belief, Budget(seconds=0.05))
    return statistics.median(speeds), (res.seconds - 0.05) * 1e3


def update_cost(problem, belief, steps: int, seed: int = 0) -> float:
    """Mean seconds per real belief update along a random-action trajectory of the true world."""
    rng, np_rng = random.Random(seed), np.random.default_rng(seed)
    s, x, b = problem.initial_state, problem.sample_hidden(np_rng), belief
    total, n = 0.0, 0
    for _ in range(steps):
        acts = problem.model.actions(s)
        a = acts[rng.randrange(len(acts))]
        s2, x, _, done, o = problem.env.step(s, x, a, rng)
        t = time.perf_counter()
        try:
            b = b.update(s, a, s2, o)
        except ImpossibleObservation:  # the world differs from the planner's model: restart
            done = True
        total += time.perf_counter() - t
        n += 1
        if done:
            s, x, b = problem.initial_state, problem.sample_hidden(np_rng), belief
        else:
            s = s2
    return total / max(n, 1)


def overshoot(problem, belief, seconds: float, depth: int) -> float:
    planner = MCTS(problem.model, MCTSSettings(max_depth=depth, exploration=1.0))
    res = planner.plan(problem.initial_state, belief, Budget(seconds=seconds))
    return res.seconds - seconds


def main(argv=None) -> list[dict]:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--domains", nargs="*", default=None)
    ap.add_argument("--sims", type=int, default=3000)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--depth", type=int, default=20)
    ap.add_argument("--updates", type=int, default=200)
    ap.add_argument("--no-compile-time", action="store_true", help="skip the first-call subprocess probe")
    args = ap.parse_args(argv)
    register_configs()
    domains = args.domains or sorted(p.stem for p in (CONF_DIR / "domain").glob("*.yaml"))
    rows = []
    for domain in domains:
        print(f"... {domain}", flush=True)
        for name, (problem, belief) in beliefs_of(load_problem(domain)).items():
            sps, mem, nodes = search_speed(problem, belief, args.sims, args.reps, args.depth)
            upd = update_cost(problem, belief, args.updates)
            over = overshoot(problem, belief, 0.05, args.depth)
            comp = compiled_speed(problem, belief, args.sims, args.reps, args.depth)
            rows.append(
                {
                    "domain": domain,
                    "belief": name,
                    "sims_per_s": sps,
                    "bytes_per_node": mem,
                    "nodes": nodes,
                    "update_us": upd * 1e6,
                    "overshoot_ms": over * 1e3,
                    "compiled_sims_per_s": comp[0] if comp else None,
                    "compiled_overshoot_ms": comp[1] if comp else None,
                }
            )
    base = next((r["sims_per_s"] for r in rows if r["domain"] == "tiger"), None)
    print(
        f"{'domain':<14} {'belief':<26} {'sims/s':>9} {'vs tiger':>8} {'B/node':>8} {'update µs':>10} "
        f"{'overshoot ms':>12} {'compiled/s':>11} {'ratio':>7} {'c.over ms':>9}"
    )
    for r in rows:
        rel = f"{r['sims_per_s'] / base:8.2f}" if base else "     n/a"
        c = r["compiled_sims_per_s"]
        comp = (
            f"{c:11.0f} {c / r['sims_per_s']:7.1f} {r['compiled_overshoot_ms']:9.2f}"
            if c
            else f"{'n/a':>11} {'n/a':>7} {'n/a':>9}"
        )
        print(
            f"{r['domain']:<14} {r['belief']:<26} {r['sims_per_s']:9.0f} {rel} {r['bytes_per_node']:8.0f} "
            f"{r['update_us']:10.1f} {r['overshoot_ms']:12.2f} {comp}"
        )
    if not args.no_compile_time:
        from compile_time import first_calls

        fc = first_calls()
        print(
            f"compiled first call: compile {fc['compile_s']:.2f} s (cold cache), load {fc['cache_load_s']:.2f} s "
            f"(warm cache), then {fc['warm_call_s'] * 1e3:.1f} ms per 10-simulation call"
        )
    return rows


if __name__ == "__main__":
    main()
