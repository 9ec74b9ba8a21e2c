"""Redraw an eval run's figure from its results files: ``python eval/figures.py RUN_DIR``."""

from __future__ import annotations

import sys

from hybridsa.experiments.figures import redraw


def main(argv=None) -> None:
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        raise SystemExit("usage: python eval/figures.py RUN_DIR")
    print(f"figure written to {redraw(argv[0])}")


if __name__ == "__main__":
    main()
