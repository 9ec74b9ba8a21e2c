"""Regenerate or check the findings: the README's one-line table and docs/findings.md, from docs/findings.yaml.

python eval/findings_table.py            # print the README section
python eval/findings_table.py --write    # rewrite README.md between the findings markers, and docs/findings.md
python eval/findings_table.py --check    # exit 1 with a diff if either differs
"""

from __future__ import annotations

import argparse
import difflib
import sys
from pathlib import Path

from hybridsa.experiments.findings import readme_section, render, render_details, render_summary, replace_section

ROOT = Path(__file__).resolve().parents[1]

__all__ = ["main", "render", "render_details", "render_summary"]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--write", action="store_true", help="rewrite the README section")
    ap.add_argument("--check", action="store_true", help="exit 1 if the README section differs")
    ap.add_argument("--root", default=str(ROOT), help="repository root (default: this checkout)")
    args = ap.parse_args(argv)
    root = Path(args.root)
    section, details = render_summary(root), render_details(root)
    readme, details_path = root / "README.md", root / "docs" / "findings.md"
    if args.write:
        readme.write_text(replace_section(readme.read_text(), section))
        details_path.write_text(details)
        print(f"wrote the findings section of {readme} and {details_path}")
        return 0
    if args.check:
        stale = 0
        current_details = details_path.read_text() if details_path.exists() else ""
        for name, current, fresh in (
            ("README.md", readme_section(readme.read_text()), section),
            ("docs/findings.md", current_details, details),
        ):
            if current != fresh:
                sys.stdout.writelines(
                    difflib.unified_diff(
                        current.splitlines(True), fresh.splitlines(True), f"{name} (committed)", f"{name} (regenerated)"
                    )
                )
                print(
                    f"\n{name} differs from docs/findings.yaml: run python eval/findings_table.py --write",
                    file=sys.stderr,
                )
                stale = 1
        if not stale:
            print("README findings table and docs/findings.md are up to date")
        return stale
    sys.stdout.write(section)
    return 0


if __name__ == "__main__":
    sys.exit(main())
