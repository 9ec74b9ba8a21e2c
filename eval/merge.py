"""Merge a sweep's run directories: ``python eval/merge.py SWEEP_DIR [OUT_DIR]``."""

from __future__ import annotations

import sys

from hybridsa.experiments.merge import merge_runs
from hybridsa.experiments.run import smallest_zero_regret_budget, zero_regret_margin


def main(argv=None) -> None:
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) not in (1, 2):
        raise SystemExit("usage: python eval/merge.py SWEEP_DIR [OUT_DIR]")
    summary = merge_runs(*argv)
    n = sum(r["n"] for r in summary["rows"])
    print(
        f"merged {len(summary['merged_from'])} runs, {n} episodes, {len(summary['rows'])} rows "
        f"-> {argv[1] if len(argv) == 2 else argv[0] + '/merged'}"
    )
    searched = sorted({r["planner"] for r in summary["rows"] if "budget" in r["setting"] and "regret" in r})
    for ref in summary.get("reference", []):
        for planner in searched:
            b = smallest_zero_regret_budget(summary, planner, ref.get("domain"))
            print(
                f"smallest_zero_regret_budget[{ref.get('domain')}, {planner}]={b}  (V* = {ref['value']:.4f}; "
                f"{zero_regret_margin({'reference': [ref]})})"
            )


if __name__ == "__main__":
    main()
