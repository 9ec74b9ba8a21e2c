"""Guided search on Tiger-40 at 100 simulations: does the search depth cap bias the net's leaf?

The search depth is ``max_depth = min(settings.max_depth, steps left in the episode)``.  Before the fix of the
guided leaf's steps to go, the leaf asked the value head with ``max_depth - depth`` steps to go: with
``guided_vs_pure``'s ``max_depth = 10`` on a 40-decision episode the head was asked about a 10-step horizon while
40 steps remained (results/learned/tiger40_depth/episodes.csv.gz, seeds 0-499, was measured so).  Now it is asked with
the steps left in the episode after the leaf, ``steps_left - depth`` (Guide.start_search; the compiled kernel's
offset in guided_leaf.py).  This runs the same net (results/learned/tiger40_pi_net.pt) in guided search at
``max_depth`` 10 and 40 on the same worlds, with the policy head alone (net_greedy), pure POMCP at 100 simulations
(its headroom) and the exact policy, and prints the paired regrets and a non-inferiority test of guided search
against the head (margin: 2 % of the headroom, the regret of pure POMCP at 100 simulations).

    python benchmarks/chapters/tiger40_search_depth.py --episodes 500
    # -> results/learned/tiger40_depth/episodes.csv.gz (every episode: max_depth, planner, seed, return)
    python benchmarks/chapters/tiger40_search_depth.py --episodes 500 --seed-base 1
    # fresh worlds, seeds 1,000,000 + i (eval_episode_seed) -> results/learned/tiger40_depth/episodes_fresh.csv.gz
"""

from __future__ import annotations

import argparse
import csv
import gzip
import os
import subprocess
import time
from pathlib import Path

import numpy as np

from hybridsa.experiments.equivalence import t_interval, tost
from hybridsa.experiments.grid import grid_points, planner_rows
from hybridsa.experiments.repo import REPO_ROOT
from hybridsa.experiments.run import episode_row
from hybridsa.experiments.smoke import compose_experiment
from hybridsa.runs.seeds import eval_episode_seed

OUT_DIR = REPO_ROOT / "results" / "learned" / "tiger40_depth"
OUT = OUT_DIR / "episodes.csv.gz"  # seed base 0 (seeds 0 .. n - 1)
OUT_FRESH = OUT_DIR / "episodes_fresh.csv.gz"  # any other seed base
DEPTHS = (10, 40)
#: the non-inferiority margin, as a share of the headroom (pure POMCP@100's regret minus the exact policy's)
MARGIN_SHARE = 0.02


def returns(depth: int, seeds: list[int], baselines: bool) -> dict[str, tuple[int | None, list[float]]]:
    """``{planner: (its max_depth or None, [return per seed])}``: guided search at 100 simulations and ``depth``,
    and with ``baselines`` the exact policy, the policy head alone and pure POMCP at 100 simulations."""
    overrides = [
        "domain.factory.max_steps=40",
        "checkpoint=results/learned/tiger40_pi_net.pt",
        "planner.budget=[100]",
        f"planner.settings.max_depth={depth}",
    ]
    if baselines:
        overrides.append("baselines.pomcp.budget=[100]")
    else:
        overrides += ["~baselines.pomcp", "~baselines.net_greedy", "~baselines.exact"]
    cfg = compose_experiment("guided_vs_pure", tuple(overrides))
    out = {}
    for _, root, _ in grid_points(cfg):
        for _, pcfg, budgets in planner_rows(root):
            name = pcfg.name if budgets[0] is None else f"{pcfg.name}@{budgets[0]}"
            md = None if budgets[0] is None else int(pcfg.settings.max_depth)  # budgetless: no search depth
            out[name] = (md, [float(episode_row("x", root, pcfg, budgets[0], {}, s)["return"]) for s in seeds])
    return out


def interval(d) -> tuple[float, float, float]:
    """``(mean, low, high)``: the mean of ``d`` and its 95 % t-interval."""
    return t_interval(d)


def paired(a, b) -> str:
    m, lo, hi = interval(np.asarray(a) - np.asarray(b))
    return f"{m:+.2f} [{lo:+.2f}, {hi:+.2f}]"


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--episodes", type=int, default=500)
    ap.add_argument("--seed-base", type=int, default=0, help="episode i runs seed eval_episode_seed(base, i)")
    ap.add_argument("--out", type=Path, default=None, help="default: episodes.csv.gz for base 0, else episodes_fresh")
    args = ap.parse_args(argv)
    out_path = args.out or (OUT if args.seed_base == 0 else OUT_FRESH)
    seeds = [eval_episode_seed(args.seed_base, i) for i in range(args.episodes)]
    t0 = time.perf_counter()
    runs: dict[tuple, list[float]] = {}
    for d in DEPTHS:
        for name, (md, rets) in returns(d, seeds, baselines=d == DEPTHS[0]).items():
            runs[(md, name)] = rets
    wall = time.perf_counter() - t0
    exact = runs[(None, "exact")]
    head = runs[(None, "net_greedy")]
    pure = next(v for (_, n), v in runs.items() if n.startswith("pomcp@"))
    print(f"seeds {seeds[0]} .. {seeds[-1]} ({len(seeds)} episodes), {wall:.0f} s")
    print("regret (exact − planner), mean [95 % t-interval]:")
    for (md, name), rets in runs.items():
        print(
            f"  {name:<18} max_depth {md if md is not None else '-':>3}: mean return {np.mean(rets):7.2f}, "
            f"regret {paired(exact, rets)}"
        )
    headroom = interval(np.asarray(exact) - np.asarray(pure))[0]
    margin = MARGIN_SHARE * headroom
    print(f"headroom (regret of pure POMCP@100 − the exact policy's 0): {headroom:.2f}; margin {margin:.3f}")
    for d in DEPTHS:
        g = runs[(d, "pomcp_guided@100")]
        diff = np.asarray(g) - np.asarray(head)
        t = tost(diff, margin=margin)
        print(
            f"  guided@100 max_depth {d} − head: {paired(g, head)}; non-inferiority (return diff > −{margin:.3f}): "
            f"90 % interval [{t.ci_low:+.3f}, {t.ci_high:+.3f}], p = {t.p_lower:.3g} "
            f"({'non-inferior' if t.p_lower < t.alpha else 'not shown non-inferior'})"
        )
    print(
        f"guided max_depth 40 − max_depth 10: {paired(runs[(40, 'pomcp_guided@100')], runs[(10, 'pomcp_guided@100')])}"
    )
    out_path.parent.mkdir(parents=True, exist_ok=True)
    with gzip.open(out_path, "wt", newline="") as f:
        w = csv.writer(f)
        w.writerow(["max_depth", "planner", "seed", "return"])
        for (md, name), rets in runs.items():
            w.writerows(["" if md is None else md, name, s, repr(r)] for s, r in zip(seeds, rets))
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, check=True)
    print(f"wrote {out_path} (commit {commit.stdout.strip()}, load average {os.getloadavg()})")


if __name__ == "__main__":
    main()
