"""The thesis's (the seed text's) Ch.5 budgets (20 s per decision on Grid5, 90 s on SeaGrid) in simulations per decision, beside ours.

The thesis gives its budgets in seconds (T = 20 s, Table 1's T = 90 s) on an i9-11900H laptop and a Xeon 8268, and no
simulation counts; its code is not public.  This turns them into simulations per decision at the rate of our Python
engine's HP² search on the same field (the committed throughput benchmark, ``sims/s`` of the PolynomialBelief row),
the closest stand-in for a Python implementation, and sets them beside the simulations per decision our compiled
HP² rows actually ran (the mean ``simulations`` column of the committed episodes, per budget).  It is an estimate of
scale, not a measurement of the thesis's code: a faster or slower implementation of it moves its column.

    python benchmarks/chapters/ch5_seed_budgets.py
    # -> benchmarks/results/ch5_seed_budgets.json and .md

Inputs (all committed): ``THROUGHPUT`` and the episodes files of ``RUNS``.  Grid5's rate stands in for Grid5-hard's
(the same grid and outcome rows; the hard layout moves the goal and the hazards).
"""

from __future__ import annotations

import argparse
import json
import re

import numpy as np

from hybridsa.experiments.paired import arm_returns
from hybridsa.experiments.repo import BENCHMARK_RESULTS, REPO_ROOT
from hybridsa.experiments.results import atomic_write_text

THROUGHPUT = "benchmarks/results/throughput_stop10.txt"
#: field -> (the seed's budget in seconds, the seed's field, the throughput row that stands in for its rate)
SEED = {"seagrid_strait": (90.0, "SeaGrid, Table 1", "seagrid_strait"), "grid5_hard": (20.0, "Grid5, Fig. 3", "grid5")}
#: field -> {budget in seconds: committed episodes of that budget's run}
RUNS = {
    "seagrid_strait": {
        0.05: "results/ch5/compiled_005/ch5_seagrid_strait/episodes.csv.gz",
        0.2: "results/ch5/compiled_020/ch5_seagrid_strait/episodes.csv.gz",
        1.5: "results/ch5/compiled_150/ch5_seagrid_strait/episodes.csv.gz",
        5.0: "results/ch5/compiled_500/ch5_seagrid_strait/episodes.csv.gz",
    },
    "grid5_hard": {
        0.05: "results/ch5/compiled_005/ch5_grid5_hard/episodes.csv.gz",
        0.2: "results/ch5/compiled_020/ch5_grid5_hard/episodes.csv.gz",
        1.5: "results/ch5/compiled_150/ch5_grid5_hard/episodes.csv.gz",
        5.0: "results/ch5/compiled_500/ch5_grid5_hard/episodes.csv.gz",
    },
}


def python_rate(text: str, domain: str) -> float:
    """The Python engine's HP² simulations per second on ``domain``: the PolynomialBelief row of the throughput
    benchmark's table (columns: domain, belief, sims/s, ...)."""
    for line in text.splitlines():
        cells = line.split()
        if len(cells) > 2 and cells[0] == domain and cells[1] == "PolynomialBelief":
            return float(cells[2])
    raise KeyError(f"{THROUGHPUT}: no PolynomialBelief row for {domain}")


def hp2_sims_per_decision(path: str) -> tuple[float, int]:
    """Mean simulations per decision of the HP² row (planner ``hp2``) over its episodes, and the episode count."""
    from hybridsa.experiments.findings import Sources

    rows = Sources(REPO_ROOT).episode_rows(path)
    sims = arm_returns(rows, "hp2", "simulations")
    return float(np.mean(list(sims.values()))), len(sims)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(BENCHMARK_RESULTS / "ch5_seed_budgets"), help="path without suffix")
    args = ap.parse_args(argv)
    text = (REPO_ROOT / THROUGHPUT).read_text()
    commit = re.search(r"# commit (\w+)", text)
    rows = []
    for field, (seed_s, seed_field, rate_row) in SEED.items():
        rate = python_rate(text, rate_row)
        seed_sims = seed_s * rate
        for budget, path in sorted(RUNS[field].items()):
            if not (REPO_ROOT / path).is_file():
                continue
            ours, n = hp2_sims_per_decision(path)
            rows.append(
                {
                    "field": field,
                    "budget_s": budget,
                    "hp2_sims_per_decision": ours,
                    "episodes": n,
                    "source": path,
                    "seed_field": seed_field,
                    "seed_budget_s": seed_s,
                    "python_rate_sims_per_s": rate,
                    "seed_sims_per_decision_at_python_rate": seed_sims,
                    "ours_over_seed": ours / seed_sims,
                }
            )
    out = {
        "command": "python benchmarks/chapters/ch5_seed_budgets.py",
        "throughput": THROUGHPUT,
        "throughput_commit": commit.group(1) if commit else None,
        "rows": rows,
    }
    lines = [
        (
            "| field | our budget | HP² sims / decision (compiled) | the thesis's budget | thesis sims / decision at our "
            "Python engine's rate | ours / thesis |"
        ),
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for r in rows:
        lines.append(
            f"| {r['field']} | {r['budget_s']:g} s | {r['hp2_sims_per_decision']:,.0f} | {r['seed_budget_s']:g} s "
            f"({r['seed_field']}) | {r['seed_sims_per_decision_at_python_rate']:,.0f} "
            f"({r['python_rate_sims_per_s']:,.0f}/s) | {r['ours_over_seed']:.3f} |"
        )
    atomic_write_text(args.out + ".json", json.dumps(out, indent=1) + "\n")
    atomic_write_text(args.out + ".md", "\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
