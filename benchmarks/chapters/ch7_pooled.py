"""Pool a Ch.7 navigation run over its random maps: average reward per robot, 95% intervals, figure.

    python benchmarks/chapters/ch7_pooled.py RUN_DIR        # RUN_DIR of ch7_nav_fixed or ch7_nav_general
    python benchmarks/chapters/ch7_pooled.py RUN_DIR --by-theta   # also: the paired difference by the episode's θ
    python benchmarks/chapters/ch7_pooled.py RUN_DIR --json OUT   # also: write the pooled rows and the paired points

The eval loop keeps one row per (planner, map); the seed reports the mean over maps and episodes
of the reward per robot, so this divides each episode's return by its number of robots and pools.
"""

from __future__ import annotations

import csv
import gzip
import json
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

from hybridsa.experiments.equivalence import t_interval


def _interval(xs) -> tuple[float, float, float, int]:
    """``(mean, ci95_low, ci95_high, n)`` with the t-interval (NaN bounds for a single value)."""
    return (*t_interval(xs), len(xs))


def _open_episodes(run_dir: str | Path):
    """The run's episodes.csv, or the episodes.csv.gz a committed run folder holds, as text."""
    path = Path(run_dir) / "episodes.csv"
    return open(path) if path.exists() else gzip.open(path.with_suffix(".csv.gz"), "rt")


def pooled(run_dir: str | Path, default_robots: int = 4) -> dict:
    """``{(planner, k): (mean, ci_low, ci_high, n)}`` of the per-robot return over maps and episodes."""
    groups = defaultdict(list)
    with _open_episodes(run_dir) as f:
        for row in csv.DictReader(f):
            setting = json.loads(row["setting"])
            k = int(setting.get("num_robots", default_robots))
            groups[(row["planner"], k)].append(float(row["return"]) / k)
    out = {}
    for key, xs in sorted(groups.items()):
        out[key] = _interval(xs)
    return out


def paired(run_dir: str | Path, a: str = "bidding", b: str = "dahiya_whittle", default_robots: int = 4) -> dict:
    """``{k: (mean, ci_low, ci_high, n)}`` of the per-robot difference ``a - b`` on the same (map, seed).

    Episodes with the same map and seed meet the same hidden θ (common random numbers), so the
    paired difference removes the map-to-map and θ-to-θ spread that dominates the unpaired intervals.
    """
    rows = defaultdict(dict)
    with _open_episodes(run_dir) as f:
        for row in csv.DictReader(f):
            setting = json.loads(row["setting"])
            setting.pop("budget", None)
            k = int(setting.get("num_robots", default_robots))
            key = (k, json.dumps(setting, sort_keys=True), row["seed"])
            rows[key][row["planner"]] = float(row["return"]) / k
    diffs = defaultdict(list)
    for (k, _, _), by in rows.items():
        if a in by and b in by:
            diffs[k].append(by[a] - by[b])
    out = {}
    for k, xs in sorted(diffs.items()):
        out[k] = _interval(xs)
    return out


def by_theta(
    run_dir: str | Path, a: str = "bidding", b: str = "dahiya_whittle", kind: str = "fixed"
) -> list[tuple[str, float, float, tuple]]:
    """The per-robot paired difference ``a - b`` split by quarter of each θ component.

    θ is recomputed from (map, seed) as the eval loop drew it (``sample_hidden`` on the episode's
    world stream); it does not depend on the human's ranges, so any nav_* run works.

    Returns:
        rows ``(component, lo, hi, (mean, ci_low, ci_high, n))``.
    """
    from hybridsa.domains.navigation import make_navigation_problem
    from hybridsa.types import make_rngs

    rets = {}
    with _open_episodes(run_dir) as f:
        for row in csv.DictReader(f):
            setting = json.loads(row["setting"])
            k = int(setting.get("num_robots", 4))
            rets[(row["planner"], k, setting["map_seed"], int(row["seed"]))] = float(row["return"]) / k
    thetas, diffs = [], []
    for (planner, k, map_seed, seed), v in rets.items():
        other = rets.get((b, k, map_seed, seed))
        if planner != a or other is None:
            continue
        prob = make_navigation_problem(kind, k, map_seed=map_seed)
        thetas.append(prob.sample_hidden(make_rngs(np.random.default_rng([seed, 0]))[0]))
        diffs.append(v - other)
    thetas, diffs = np.asarray(thetas), np.asarray(diffs)
    out = []
    for j, name in enumerate(("θ_I", "θ_II")):
        for lo in (0.0, 0.25, 0.5, 0.75):
            mask = (thetas[:, j] >= lo) & (thetas[:, j] < lo + 0.25)
            if mask.sum() > 1:
                out.append((name, lo, lo + 0.25, _interval(diffs[mask])))
    return out


def write_json(run_dir: str | Path, out: str | Path, command: str) -> dict:
    """Write the pooled per-robot rows and the paired bidding − Dahiya points per k (docs/findings.yaml form).

    Returns:
        ``{"command", "pooled": [{planner, k, mean, lo, hi, n}], "points": [{x: k, mean, lo, hi, n}]}``.
    """
    doc = {
        "command": command,
        "pooled": [
            {"planner": p, "k": k, "mean": m, "lo": lo, "hi": hi, "n": n}
            for (p, k), (m, lo, hi, n) in pooled(run_dir).items()
        ],
        "points": [{"x": k, "mean": m, "lo": lo, "hi": hi, "n": n} for k, (m, lo, hi, n) in paired(run_dir).items()],
    }
    Path(out).write_text(json.dumps(doc, indent=1) + "\n")
    return doc


def main(run_dir: str, split_by_theta: bool = False, json_out: str | None = None) -> None:
    res = pooled(run_dir)
    for (planner, k), (m, lo, hi, n) in res.items():
        print(f"{planner:>15s} k={k}: per-robot reward {m:8.2f}  95% CI [{lo:.2f}, {hi:.2f}]  n={n}")
    for k, (m, lo, hi, n) in paired(run_dir).items():
        print(f"  paired bidding - dahiya_whittle k={k}: {m:+8.2f}  95% CI [{lo:.2f}, {hi:.2f}]  n={n}")
    diffs = paired(run_dir)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, axd) = plt.subplots(1, 2, figsize=(10, 4))
    for planner in sorted({p for p, _ in res}):
        ks = sorted(k for p, k in res if p == planner)
        ms = [res[(planner, k)][0] for k in ks]
        err = [
            [res[(planner, k)][0] - res[(planner, k)][1] for k in ks],
            [res[(planner, k)][2] - res[(planner, k)][0] for k in ks],
        ]
        ax.errorbar(ks, ms, yerr=err, marker="o", capsize=3, label=planner)
    ax.set_xlabel("robots k")
    ax.set_ylabel("average reward per robot (95% CI)")
    ax.grid(alpha=0.3)
    ax.legend()
    # The paired difference is the comparison that matters: same map, same hidden θ, same world.
    ks = sorted(diffs)
    axd.errorbar(
        ks,
        [diffs[k][0] for k in ks],
        yerr=[[diffs[k][0] - diffs[k][1] for k in ks], [diffs[k][2] - diffs[k][0] for k in ks]],
        marker="o",
        capsize=3,
        color="k",
    )
    axd.axhline(0.0, color="grey", lw=1, ls="--")
    axd.set_xlabel("robots k")
    axd.set_ylabel("bidding − Dahiya per robot (paired, 95% CI)")
    axd.grid(alpha=0.3)
    fig.suptitle(Path(run_dir).name)
    fig.tight_layout()
    fig.savefig(Path(run_dir) / "per_robot.png", dpi=120)
    print(f"figure: {Path(run_dir) / 'per_robot.png'}")
    if split_by_theta:
        for name, lo, hi, (m, clo, chi, n) in by_theta(run_dir):
            print(
                f"  {name} in [{lo:.2f}, {hi:.2f}): bidding - dahiya_whittle {m:+8.2f}  95% CI [{clo:.2f}, {chi:.2f}]  n={n}"
            )

    if json_out:
        write_json(run_dir, json_out, "python benchmarks/chapters/ch7_pooled.py " + " ".join(sys.argv[1:]))
        print(f"wrote {json_out}")


if __name__ == "__main__":
    rest = sys.argv[2:]
    main(sys.argv[1], "--by-theta" in rest, rest[rest.index("--json") + 1] if "--json" in rest else None)
