"""Thesis Ch.6 Fig. 3a-c and the paired table from a ``ch6_uav`` run: ``python eval/ch6_figures.py RUN_DIR``.

Writes RUN_DIR/ch6_uav_fig3{a,b,c}.png (from summary.json) and RUN_DIR/findings.md (paired on seeds, from
episodes.csv). The verdicts are the README's F10 row, computed from the committed episodes.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from ch6_panels import draw_panels, findings, findings_markdown  # eval/ch6_panels.py

from hybridsa.experiments.results import EpisodesFile


def main(argv=None) -> None:
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        raise SystemExit(__doc__)
    run_dir = Path(argv[0])
    summary = json.loads((run_dir / "summary.json").read_text())
    for p in draw_panels(summary, run_dir):
        print(f"figure written to {p}")
    text = findings_markdown(findings(EpisodesFile(run_dir / "episodes.csv").rows))
    (run_dir / "findings.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
