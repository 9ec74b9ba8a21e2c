"""Guided search on Tiger-40 at 100 simulations: does the search depth cap bias the net's leaf?

The compiled guided leaf asks the value head for the value with ``max_depth - depth`` steps to go, where
``max_depth = min(settings.max_depth, steps left in the episode)``.  With ``guided_vs_pure``'s ``max_depth = 10`` on a
40-decision episode the head is asked about a 10-step horizon while 40 steps remain, so the search plans a shorter
problem than the one the policy head was trained on.  This runs the same net (docs/learned/tiger40_pi_net.pt) at
``max_depth`` 10 and 40 on the same worlds, with the exact policy, and prints the paired regrets.

    python benchmarks/chapters/tiger40_search_depth.py --episodes 500
    # -> docs/learned/tiger40_depth/episodes.csv.gz (every episode: max_depth, planner, seed, return)
"""

from __future__ import annotations

import argparse
import csv
import gzip
import os
import subprocess

import numpy as np

from hybridsa.experiments.grid import grid_points, planner_rows
from hybridsa.experiments.repo import REPO_ROOT
from hybridsa.experiments.run import episode_row
from hybridsa.experiments.smoke import compose_experiment

OUT = REPO_ROOT / "docs" / "learned" / "tiger40_depth" / "episodes.csv.gz"
DEPTHS = (10, 40)


def returns(depth: int, episodes: int) -> dict[str, list[float]]:
    """``{planner: [return of seed 0 .. episodes - 1]}`` for guided search at 100 simulations and the exact policy."""
    cfg = compose_experiment(
        "guided_vs_pure",
        (
            "domain.factory.max_steps=40",
            "checkpoint=docs/learned/tiger40_pi_net.pt",
            "planner.budget=[100]",
            "~baselines.pomcp",
            "~baselines.net_greedy",
            f"planner.settings.max_depth={depth}",
        ),
    )
    out = {}
    for _, root, _ in grid_points(cfg):
        for _, pcfg, budgets in planner_rows(root):
            out[pcfg.name] = [float(episode_row("x", root, pcfg, budgets[0], {}, s)["return"]) for s in range(episodes)]
    return out


def paired(a, b) -> str:
    d = np.asarray(a) - np.asarray(b)
    from scipy import stats

    half = float(stats.t.ppf(0.975, len(d) - 1)) * d.std(ddof=1) / np.sqrt(len(d))
    return f"{d.mean():+.2f} [{d.mean() - half:+.2f}, {d.mean() + half:+.2f}]"


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--episodes", type=int, default=500)
    args = ap.parse_args(argv)
    runs = {d: returns(d, args.episodes) for d in DEPTHS}
    guided = {d: next(v for k, v in runs[d].items() if k != "exact") for d in DEPTHS}
    exact = runs[DEPTHS[0]]["exact"]
    for d in DEPTHS:
        print(
            f"max_depth {d}: guided {np.mean(guided[d]):.2f}, exact {np.mean(exact):.2f}, regret {paired(exact, guided[d])}"
        )
    print(f"guided max_depth 40 − max_depth 10: {paired(guided[40], guided[10])}")
    OUT.parent.mkdir(parents=True, exist_ok=True)
    with gzip.open(OUT, "wt", newline="") as f:
        w = csv.writer(f)
        w.writerow(["max_depth", "planner", "seed", "return"])
        for d in DEPTHS:
            for name, rets in runs[d].items():
                w.writerows([d, name, s, repr(r)] for s, r in enumerate(rets))
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, check=True)
    print(f"wrote {OUT} (commit {commit.stdout.strip()}, load average {os.getloadavg()})")


if __name__ == "__main__":
    main()
