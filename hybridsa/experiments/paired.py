"""Paired differences A − B on common seeds from an eval run's episodes.csv, per value of a swept key.

    python -m hybridsa.experiments.paired RUN_DIR A B [--x KEY] [--json OUT]

A and B are ``planner`` or ``planner@key=value,key=value`` (a subset of the swept setting; values are
compared as strings, so ``p_m=50`` and ``p_m=same`` both work).  For each value of ``--x`` that both
arms ran (without ``--x``: one point, x = "all"), the seeds both ran are paired and the mean difference gets a 95 % t-interval.  ``--json``
writes the points in the form ``docs/findings.yaml`` reads (x, mean, lo, hi, n) with the command.
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

from hybridsa.experiments.equivalence import t_interval


def _arm(text: str) -> tuple[str, dict[str, str]]:
    planner, _, rest = text.partition("@")
    where = dict(kv.split("=", 1) for kv in rest.split(",") if kv)
    return planner, where


def arm_returns(rows: list[dict], arm: str, column: str = "return") -> dict[int, float]:
    """``{seed: value}`` of one column (the return by default; ``failed`` reads as 0/1) for arm ``planner`` or
    ``planner@key=value,...`` in episodes.csv rows (the last row of a seed wins, as a resumed run appends)."""
    planner, where = _arm(arm)
    out = {}
    for r in rows:
        if r["planner"] == planner and all(str(json.loads(r["setting"]).get(k)) == v for k, v in where.items()):
            v = r[column]
            out[int(r["seed"])] = float(v == "True") if v in ("True", "False") else float(v)
    if not out:
        raise KeyError(f"no episode of arm {arm!r}")
    return out


def paired(rows: list[dict], a: str, b: str, x: str | None = None) -> list[dict]:
    """Points ``{x, mean, lo, hi, n}`` of return(A) − return(B) over common seeds, per value of ``x``.

    Args:
        rows: episodes.csv rows as dicts (``planner``, ``setting`` JSON, ``seed``, ``return``).
        a, b: arms, ``planner`` or ``planner@key=value,...``.
        x: the swept setting key the points are indexed by; None: one point over all settings of each arm.
    """
    arms = {"a": _arm(a), "b": _arm(b)}
    ret: dict = defaultdict(dict)
    for r in rows:
        setting = json.loads(r["setting"])
        for name, (planner, where) in arms.items():
            chosen = r["planner"] == planner and all(str(setting.get(k)) == v for k, v in where.items())
            if chosen and (x is None or x in setting):
                ret[(name, "all" if x is None else setting[x])][int(r["seed"])] = float(r["return"])
    out = []
    for xv in sorted({k[1] for k in ret}, key=str):
        ra, rb = ret.get(("a", xv), {}), ret.get(("b", xv), {})
        seeds = sorted(set(ra) & set(rb))
        if len(seeds) < 2:
            continue
        d = np.array([ra[s] - rb[s] for s in seeds])
        mean, lo, hi = t_interval(d)
        out.append({"x": xv, "mean": mean, "lo": lo, "hi": hi, "n": len(d)})
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--x", default=None)
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    with open(Path(args.run_dir) / "episodes.csv") as f:
        points = paired(list(csv.DictReader(f)), args.a, args.b, args.x)
    for p in points:
        print(f"{args.x or 'x'} = {p['x']}: {p['mean']:+.3f} [{p['lo']:+.3f}, {p['hi']:+.3f}] (n = {p['n']})")
    if args.json:
        Path(args.json).write_text(
            json.dumps({"a": args.a, "b": args.b, "x": args.x, "points": points}, indent=1) + "\n"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
