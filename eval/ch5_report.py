"""Ch.5 reports from an eval run directory (reads summary.json, writes Markdown beside it).

python eval/ch5_report.py seagrid RUN_DIR   -> RUN_DIR/table.md (ours vs seed Table 1)
python eval/ch5_report.py grid5 RUN_DIR     -> RUN_DIR/table.md
python eval/ch5_report.py scaling RUN_DIR   -> RUN_DIR/scaling.md, RUN_DIR/scaling.png
python eval/ch5_report.py field RUN_DIR     -> RUN_DIR/table.md, RUN_DIR/field.json (issue #17 fields:
    ch5_seagrid_strait, ch5_grid5_hard, the simplex experiments: baselines, HP², particles per M, paired)
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import ch5_tables as ch5_report  # eval/ch5_tables.py, beside this script

from hybridsa.experiments.results import EpisodesFile


def paired(run_dir: Path) -> str:
    rows = EpisodesFile(run_dir / "episodes.csv").rows
    return "Paired on seeds (common random numbers):\n\n" + ch5_report.paired_table(rows)


def main(argv: list[str]) -> None:
    if len(argv) != 2 or argv[0] not in ("seagrid", "grid5", "scaling", "field"):
        raise SystemExit(__doc__)
    kind, run_dir = argv[0], Path(argv[1])
    # field tables read episodes.csv alone (a run still in progress has no summary.json yet)
    summary_path = run_dir / "summary.json"
    summary = json.loads(summary_path.read_text()) if summary_path.exists() or kind != "field" else {}
    rows = EpisodesFile(run_dir / "episodes.csv").rows
    if kind == "field":
        out = run_dir / "table.md"
        out.write_text(ch5_report.field_table(rows))
        points = {}
        for pt in sorted({ch5_report.point_of(r) for r in rows}):
            sub = [r for r in rows if ch5_report.point_of(r) == pt]
            points[pt] = {
                "rows": ch5_report.field_rows(sub),
                "paired": ch5_report.field_paired(sub),
                "sosas_paired": ch5_report.field_paired(sub, against=lambda n: n == "sosas"),
            }
        (run_dir / "field.json").write_text(
            json.dumps({"experiment": summary.get("experiment"), "points": points}, indent=1)
        )
    elif kind == "seagrid":
        out = run_dir / "table.md"
        out.write_text(ch5_report.seagrid_table(summary, rows) + "\n" + paired(run_dir))
    elif kind == "grid5":
        out = run_dir / "table.md"
        out.write_text(ch5_report.grid5_table(summary, rows) + "\n" + paired(run_dir))
    else:
        ns = sorted({r["setting"]["num_params"] for r in summary["rows"]})
        ms = sorted({r["setting"]["num_particles"] for r in summary["rows"] if r["planner"] != "hp2"})
        times = ch5_report.update_times(ns, ms)
        out = run_dir / "scaling.md"
        out.write_text(
            ch5_report.scaling_table(summary, times, rows) + "\nRMS error of the posterior mean against "
            "the exact belief after 30 real updates (5 true θ per N):\n\n" + ch5_report.accuracy_table(times)
        )
        ch5_report.plot_scaling(summary, times, run_dir / "scaling.png", rows)
    print(out.read_text())
    print(f"written to {out}")


if __name__ == "__main__":
    main(sys.argv[1:])
