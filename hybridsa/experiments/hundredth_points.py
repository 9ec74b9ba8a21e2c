"""Collect the issue #20 comparisons of results/learned/hundredth/*_paired.json into the points the findings table reads.

    python -m hybridsa.experiments.hundredth_points [--dir results/learned/hundredth]

Writes ``<dir>/points.json``: ``hundredth`` (guided at b vs pure at 100·b) and ``equal_time`` (guided vs pure at
the same wall time), each a list of ``{x, mean, lo, hi, n}`` (x = the domain), plus ``margins`` (2 % of |pure's
return| per domain, the margin each comparison was run with) and ``headroom`` (pure at 100·b − pure at b, where
it was run). The comparisons are picked by their arm names (``SELECT``), one per domain and kind; a pair
``(stem, a, b)`` reads ``<stem>_paired.json`` instead of the domain's own file (the confirmations on 2000 fresh
seeds: equal time at 2 ms on sa_simplex and uav_continuous_wide, seq_3x10's lookahead, both parts, the
Dirichlet UAV at 1/100, and uav_continuous_wide6 at equal time, 6000 seeds).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

#: (file stem, domain label) -> arm pairs (a, b) for hundredth / equal_time / headroom
SELECT = {
    ("uav_h12", "Ch.4 uav_h12"): {
        "hundredth": ("guided_100", "pure_10000"),
        "equal_time": ("guided_100_t", "pure_1000_t"),
    },
    ("tag", "Tag"): {"hundredth": ("guided_100", "pure_10000"), "equal_time": ("guided_100_t", "pure_150_t")},
    ("sa_simplex_prior", "Ch.5 sa_simplex"): {
        "hundredth": ("guided", "pure_100x"),
        "equal_time": ("sa_simplex_2ms_confirm", "guided_time", "pure_time"),
        "headroom": ("pure_100x", "pure_same"),
    },
    # Ch.7: the net's exact one-step lookahead (<= 64 net evaluations per decision); in that run pure search at 10^4
    # took as long per decision as the lookahead (29.3 vs 28.8 ms), so the one comparison is both parts
    ("seq_3x10_prior", "Ch.7 seq_3x10"): {
        "hundredth": ("seq_3x10_lookahead_confirm", "lookahead", "pure_100x"),
        "equal_time": ("seq_3x10_lookahead_confirm", "lookahead", "pure_100x"),
        "headroom": ("pure_100x", "pure_same"),
    },
    ("uav_continuous", "Ch.6 uav_continuous"): {
        "hundredth": ("guided", "pure_100x"),
        "equal_time": ("uav_continuous_time_curve", "guided_0.002", "pure_0.002"),
        "headroom": ("pure_100x", "pure_same"),
    },
    ("uav_continuous_wide", "Ch.6 uav_continuous_wide"): {
        "hundredth": ("guided", "pure_100x"),
        "equal_time": ("uav_continuous_wide_confirm", "guided_time_2ms", "pure_time_2ms"),
        "headroom": ("pure_100x", "pure_same"),
    },
    # Ch.6 on 6 waypoints, where pure search is slow to reach its plateau: guided at 3 simulations against the pure
    # row with the smallest budget whose time per decision is at least guided's (pure at 40: 0.281 vs 0.266 ms),
    # the rule fixed before the 6000-seed run; the 1/100 row and the references on its first 2000 seeds
    ("uav_continuous_wide6_references", "Ch.6 uav_continuous_wide6"): {
        "hundredth": ("guided", "pure_100x"),
        "equal_time": ("uav_continuous_wide6_equal_time", "guided_3", "pure_40"),
        "headroom": ("pure_100x", "pure_same"),
    },
    ("uav_continuous_ba_v2", "Ch.6 uav_continuous_ba"): {
        "hundredth": ("uav_continuous_ba_confirm", "guided", "pure_100x"),
        "equal_time": ("guided_time", "pure_time"),
        "headroom": ("pure_100x", "pure_same"),
    },
}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dir", default="results/learned/hundredth", type=Path)
    args = ap.parse_args(argv)
    out: dict = {
        "command": "python -m hybridsa.experiments.hundredth_points",
        "hundredth": [],
        "equal_time": [],
        "headroom": [],
        "margins": {},
    }
    for (stem, label), kinds in SELECT.items():
        path = args.dir / f"{stem}_paired.json"
        if not path.is_file():
            print(f"skip {label}: {path} missing", file=sys.stderr)
            continue
        for kind, pair in kinds.items():
            src = args.dir / f"{pair[0]}_paired.json" if len(pair) == 3 else path
            pair = pair[-2:]
            comps = {(c["a"], c["b"]): c for c in json.loads(src.read_text())["comparisons"]}
            c = comps.get(pair)
            if c is None:
                raise SystemExit(f"{src}: no comparison {pair[0]} - {pair[1]} (have {sorted(comps)})")
            out[kind].append({"x": label, "mean": c["mean"], "lo": c["ci95"][0], "hi": c["ci95"][1], "n": c["n"]})
            if kind == "hundredth":
                out["margins"][label] = c["margin"]
    (args.dir / "points.json").write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {args.dir / 'points.json'}: " + ", ".join(f"{k} {len(out[k])}" for k in ("hundredth", "equal_time")))
    return 0


if __name__ == "__main__":
    sys.exit(main())
