"""A sweep kept as one run folder per variant: each variant's arms, mean return with its 95 % t-interval.

    python benchmarks/chapters/sweep_table.py results/standard_problems/rs15_puct_sweep [--out TABLE.md]

Every subfolder of the directory holds one run's committed ``episodes.csv.gz`` (or ``episodes.csv``); the variant is
the subfolder's name (what the run changed: ``c20.0_mix0.1``), the arms are the run's (planner, setting) pairs.
Printed as a markdown table, one row per variant, one column per arm.
"""

from __future__ import annotations

import argparse
import csv
import gzip
import json
from collections import defaultdict
from pathlib import Path

from hybridsa.experiments.equivalence import t_interval
from hybridsa.experiments.results import atomic_write_text


def read_rows(folder: Path) -> list[dict]:
    """The episodes of one variant's run folder, as csv dicts."""
    path = folder / "episodes.csv.gz"
    with gzip.open(path, "rt") if path.exists() else open(folder / "episodes.csv") as f:
        return list(csv.DictReader(f))


def arm_label(row: dict) -> str:
    setting = json.loads(row["setting"])
    return row["planner"] + "".join(f" {k}={v}" for k, v in sorted(setting.items()))


def table(directory: Path) -> str:
    """``| variant | <arm> ... |`` with ``mean [lo, hi] (n)`` cells, variants sorted by name."""
    cells: dict[str, dict[str, str]] = {}
    arms: list[str] = []
    for folder in sorted(p for p in directory.iterdir() if p.is_dir()):
        returns = defaultdict(list)
        for r in read_rows(folder):
            returns[arm_label(r)].append(float(r["return"]))
        for arm, xs in returns.items():
            mean, lo, hi = t_interval(xs)
            cells.setdefault(folder.name, {})[arm] = f"{mean:.2f} [{lo:.2f}, {hi:.2f}] ({len(xs)})"
            if arm not in arms:
                arms.append(arm)
    lines = ["| variant | " + " | ".join(arms) + " |", "| --- |" + " --- |" * len(arms)]
    for variant, by_arm in cells.items():
        lines.append(f"| {variant} | " + " | ".join(by_arm.get(a, "") for a in arms) + " |")
    return "\n".join(lines) + "\n"


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("directory", type=Path)
    ap.add_argument("--out", type=Path, help="also write the table here (atomically)")
    args = ap.parse_args(argv)
    text = table(args.directory)
    print(text, end="")
    if args.out is not None:
        atomic_write_text(args.out, text)


if __name__ == "__main__":
    main()
