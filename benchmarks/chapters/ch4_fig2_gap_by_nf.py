"""Collect ch4_fig2_gap.py runs at several n_f into one file: the saving over Feng's MDP per n_f at one budget.

    python benchmarks/chapters/ch4_fig2_gap_by_nf.py --budget 100000 --out benchmarks/results/ch4_fig2_gap_by_nf.json \
        benchmarks/results/ch4_fig2_gap.json benchmarks/results/ch4_fig2_gap_nf1.json ...

Each input is a ``benchmarks/chapters/ch4_fig2_gap.py`` result (one n_f, rows per budget). Writes ``points`` in the form
``docs/findings.yaml`` reads, x = n_f: the exact-regret saving over the deterministic MDP with its 95 % interval,
plus per n_f the exact bound V* − V_det, the regret and the share of the bound found.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path


def collect(paths: list[Path], budget: int) -> dict:
    """``{"budget", "sources", "points": [{x: n_f, mean, lo, hi, n}], "rows": [...]}`` sorted by n_f.

    Raises:
        ValueError: an input has no row at ``budget``, or two inputs give the same n_f.
    """
    rows = {}
    for path in paths:
        doc = json.loads(Path(path).read_text())
        hit = [r for r in doc["rows"] if r["budget"] == budget]
        if not hit:
            raise ValueError(f"{path} has no row at budget {budget} (budgets: {[r['budget'] for r in doc['rows']]})")
        r = hit[0]
        if r["n_f"] in rows:
            raise ValueError(f"n_f = {r['n_f']} appears twice ({path})")
        rows[r["n_f"]] = dict(r, source=str(path), source_command=doc["command"])
    out = []
    for n_f in sorted(rows):
        r = rows[n_f]
        out.append(
            {
                "n_f": n_f,
                "episodes": r["episodes"],
                "max_saving_vs_det": r["max_saving_vs_det"],
                "pomcp_sum_gap": r["pomcp_sum_gap"],
                "saving_vs_det": r["saving_vs_det"],
                "found_fraction": r["found_fraction"],
                "paired_return_vs_det": r["paired_return_vs_det"],
                "seconds_per_episode": r["seconds_per_episode"],
                "source": r["source"],
                "source_command": r["source_command"],
            }
        )
    points = [
        {
            "x": int(r["n_f"]) if float(r["n_f"]).is_integer() else r["n_f"],
            "mean": r["saving_vs_det"][0],
            "lo": r["saving_vs_det"][1],
            "hi": r["saving_vs_det"][2],
            "n": r["episodes"],
        }
        for r in out
    ]
    return {"budget": budget, "points": points, "rows": out}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--budget", type=int, required=True)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("inputs", type=Path, nargs="+")
    args = ap.parse_args(argv)
    doc = collect(args.inputs, args.budget)
    doc["command"] = "python benchmarks/chapters/ch4_fig2_gap_by_nf.py " + " ".join(
        ["--budget", str(args.budget), "--out", str(args.out)] + [str(p) for p in args.inputs]
    )
    args.out.write_text(json.dumps(doc, indent=1) + "\n")
    for r in doc["rows"]:
        s = r["saving_vs_det"]
        print(
            f"n_f = {r['n_f']:>4}: bound {r['max_saving_vs_det']:.4f}, saving {s[0]:+.3f} [{s[1]:+.3f}, {s[2]:+.3f}]"
            f" (n = {r['episodes']})"
        )
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
