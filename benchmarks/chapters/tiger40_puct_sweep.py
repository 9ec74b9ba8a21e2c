"""Tiger-40: why guided search at 100 simulations does worse than its own policy head, and which PUCT setting fixes it.

On Tiger-40 the policy head alone (net_greedy) plays the exact policy on every seed, so any action the search changes
is a loss.  Guided search ranks actions by visits under PUCT: ``q + c * p * sqrt(N) / (1 + n)``, with the head's prior
``p`` mixed with ``prior_mix`` of uniform.  Tiger's returns span about 120 per episode (a wrong door costs 100), so
at c = 20 (pomcp_guided.yaml) the Q noise of 100 simulations outweighs the prior, and the visits follow the noise.
This sweeps c and prior_mix on one set of seeds (``--seed-base``, the choice) and runs the chosen setting against the
default on fresh seeds (``--confirm-base``), with the head, pure POMCP at 100 (the headroom) and the exact policy.

    python benchmarks/chapters/tiger40_puct_sweep.py --seed-base 2 --confirm-base 3 --episodes 500
    # -> results/learned/tiger40_depth/puct_sweep.csv.gz (every episode: stage, exploration, prior_mix, planner, seed,
    #    return) and the printed choice, paired intervals and the non-inferiority test (margin 2 % of the headroom)
"""

from __future__ import annotations

import argparse
import csv
import gzip
import os
import subprocess
import time

import numpy as np

from hybridsa.experiments.equivalence import t_interval, tost
from hybridsa.experiments.grid import grid_points, planner_rows
from hybridsa.experiments.repo import REPO_ROOT
from hybridsa.experiments.run import episode_row
from hybridsa.experiments.smoke import compose_experiment
from hybridsa.runs.seeds import eval_episode_seed

OUT = REPO_ROOT / "results" / "learned" / "tiger40_depth" / "puct_sweep.csv.gz"
EXPLORATION = (20.0, 50.0, 100.0, 200.0, 400.0)
PRIOR_MIX = (0.1, 0.0)
DEFAULT = (20.0, 0.1)  # conf/planner/pomcp_guided.yaml
MARGIN_SHARE = 0.02  # of the headroom: pure POMCP@100's regret


def run(seeds: list[int], c: float | None, mix: float | None, baselines: bool) -> dict[str, list[float]]:
    """``{planner: [return per seed]}``: guided search at 100 simulations, depth 40, with exploration ``c`` and
    ``prior_mix`` (None: no guided row), and with ``baselines`` the exact policy, the head and pure POMCP@100."""
    overrides = ["domain.factory.max_steps=40", "checkpoint=results/learned/tiger40_pi_net.pt", "planner.budget=[100]"]
    overrides += ["planner.settings.max_depth=40"]
    if c is not None:
        overrides += [f"planner.settings.exploration={c}", f"planner.factory.prior_mix={mix}"]
    if baselines:
        overrides.append("baselines.pomcp.budget=[100]")
    else:
        overrides += ["~baselines.pomcp", "~baselines.net_greedy", "~baselines.exact"]
    out = {}
    for _, root, _ in grid_points(compose_experiment("guided_vs_pure", tuple(overrides))):
        for _, pcfg, budgets in planner_rows(root):
            if c is None and pcfg.name == "pomcp_guided":
                continue
            name = pcfg.name if budgets[0] is None else f"{pcfg.name}@{budgets[0]}"
            out[name] = [float(episode_row("x", root, pcfg, budgets[0], {}, s)["return"]) for s in seeds]
    return out


def interval(d) -> tuple[float, float, float]:
    return t_interval(d)


def fmt(d) -> str:
    m, lo, hi = interval(d)
    return f"{m:+.2f} [{lo:+.2f}, {hi:+.2f}]"


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--episodes", type=int, default=500)
    ap.add_argument("--seed-base", type=int, default=2, help="the sweep's seeds: eval_episode_seed(base, i)")
    ap.add_argument("--confirm-base", type=int, default=3, help="fresh seeds for the chosen setting")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    rows = []  # (stage, c, mix, planner, seed, return)
    sweep_seeds = [eval_episode_seed(args.seed_base, i) for i in range(args.episodes)]
    refs = run(sweep_seeds, None, None, baselines=True)
    for name, rets in refs.items():
        rows += [("sweep", "", "", name, s, r) for s, r in zip(sweep_seeds, rets)]
    head = np.asarray(refs["net_greedy"])
    means = {}
    print(f"sweep on seeds {sweep_seeds[0]} .. {sweep_seeds[-1]}: guided@100 − head, by (c, prior_mix)")
    for c in EXPLORATION:
        for mix in PRIOR_MIX:
            g = run(sweep_seeds, c, mix, baselines=False)["pomcp_guided@100"]
            rows += [("sweep", c, mix, "pomcp_guided@100", s, r) for s, r in zip(sweep_seeds, g)]
            means[(c, mix)] = float(np.mean(g))
            print(f"  c {c:5.0f}, prior_mix {mix:.1f}: {fmt(np.asarray(g) - head)}")
    best = max(means, key=lambda k: (means[k], -k[0]))  # the highest mean return; ties: the smaller c
    print(f"chosen on these seeds: c {best[0]:g}, prior_mix {best[1]:g} (default c {DEFAULT[0]:g}, {DEFAULT[1]:g})")
    seeds = [eval_episode_seed(args.confirm_base, i) for i in range(args.episodes)]
    refs = run(seeds, None, None, baselines=True)
    for name, rets in refs.items():
        rows += [("confirm", "", "", name, s, r) for s, r in zip(seeds, rets)]
    exact, head = np.asarray(refs["exact"]), np.asarray(refs["net_greedy"])
    pure = np.asarray(next(v for n, v in refs.items() if n.startswith("pomcp@")))
    margin = MARGIN_SHARE * interval(exact - pure)[0]
    print(f"confirmation on fresh seeds {seeds[0]} .. {seeds[-1]}; margin {margin:.3f} (2 % of pure@100's regret)")
    control = tost(pure - head, margin=margin)
    print(f"  control pure@100 − head: {fmt(pure - head)}, non-inferiority p = {control.p_lower:.3g} (must fail)")
    for c, mix in dict.fromkeys([DEFAULT, best]):
        g = np.asarray(run(seeds, c, mix, baselines=False)["pomcp_guided@100"])
        rows += [("confirm", c, mix, "pomcp_guided@100", s, r) for s, r in zip(seeds, g)]
        t = tost(g - head, margin=margin)
        verdict = "non-inferior" if t.p_lower < t.alpha else "not shown non-inferior"
        print(
            f"  guided c {c:g}, prior_mix {mix:g} − head: {fmt(g - head)}; regret {fmt(exact - g)}; "
            f"non-inferiority p = {t.p_lower:.3g} ({verdict})"
        )
    OUT.parent.mkdir(parents=True, exist_ok=True)
    with gzip.open(OUT, "wt", newline="") as f:
        w = csv.writer(f)
        w.writerow(["stage", "exploration", "prior_mix", "planner", "seed", "return"])
        w.writerows(rows)
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, check=True)
    print(f"wrote {OUT} in {time.perf_counter() - t0:.0f} s (commit {commit.stdout.strip()}, load {os.getloadavg()})")


if __name__ == "__main__":
    main()
