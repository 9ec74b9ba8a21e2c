"""Merge the episodes.csv of several eval runs into one, renaming each run's planner rows, for the paired differences.

    python -m hybridsa.experiments.merge_episodes OUT_DIR RUN_DIR[:PLANNER=NEW_NAME] ...

Runs of the same seeds (eval.seed, eval.episodes) pair across runs; a run whose config differs (here the
exploration constant) cannot share a run directory (its fingerprint differs), so its rows are merged afterwards
and paired with ``python -m hybridsa.experiments.paired OUT_DIR A B``.
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) < 2:
        raise SystemExit(__doc__)
    out = Path(argv[0])
    out.mkdir(parents=True, exist_ok=True)
    rows, fields = [], None
    for spec in argv[1:]:
        run, _, rename = spec.partition(":")
        old, _, new = rename.partition("=")
        with open(Path(run) / "episodes.csv", newline="") as f:
            for r in csv.DictReader(f):
                fields = fields or list(r)
                if old and r["planner"] == old:
                    r["planner"] = new
                rows.append(r)
    with open(out / "episodes.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)
    print(f"{len(rows)} rows -> {out / 'episodes.csv'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
