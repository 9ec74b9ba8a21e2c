"""Merge a sweep's run directories: ``python eval/merge.py SWEEP_DIR [OUT_DIR]``."""

from __future__ import annotations

import sys

from hybridsa.experiments.merge import merge_runs


def main(argv=None) -> None:
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) not in (1, 2):
        raise SystemExit("usage: python eval/merge.py SWEEP_DIR [OUT_DIR]")
    summary = merge_runs(*argv)
    n = sum(r["n"] for r in summary["rows"])
    print(f"merged {len(summary['merged_from'])} runs, {n} episodes, {len(summary['rows'])} rows "
          f"-> {argv[1] if len(argv) == 2 else argv[0] + '/merged'}")


if __name__ == "__main__":
    main()
