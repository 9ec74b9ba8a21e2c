"""Guided search at budget b against pure POMCP at 100·b and at equal wall time (issue #20): the numbers.

Reads the episodes.csv of eval runs (eval/evaluate.py, same eval.seed so the seeds pair across runs) and
writes ``<domain>_summary.json`` (per arm: return, interval, steps, decision seconds, simulations per
second) and ``<domain>_paired.json`` (per comparison: the paired difference A − B with its 95 %
t-interval and the TOST of hybridsa/experiments/equivalence.py against ±margin, margin = ``--margin``
× |mean return of B| on the paired seeds, fixed by this rule before the runs).

    python -m hybridsa.experiments.hundredth --domain tag --out results/learned/hundredth \\
        --arm guided=outputs/hundredth/tag_100x:pomcp_guided@budget=100 \\
        --arm pure_100x=outputs/hundredth/tag_100x:pomcp@budget=10000 \\
        --compare guided pure_100x 100x

Decision seconds are step-weighted over the arm's episodes after dropping its first episode in file
order (that one pays the numba cache load and the model lowering: ~1 s per decision in it, which in
a plain mean over 500 episodes would add ~2 ms to every decision). Simulations per second =
simulations per decision / decision seconds (belief update excluded, as in ``mean_decision_seconds``).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from pathlib import Path

import numpy as np

from hybridsa.experiments.equivalence import t_interval, tost


def load_arm(spec: str) -> dict:
    """``RUN_DIR:planner@key=value,...`` → {seed: row} of the matching episodes.csv rows (file order kept)."""
    run, _, sel = spec.partition(":")
    planner, _, rest = sel.partition("@")
    where = dict(kv.split("=", 1) for kv in rest.split(",") if kv)
    rows = {}
    with open(Path(run) / "episodes.csv", newline="") as f:
        for r in csv.DictReader(f):
            setting = json.loads(r["setting"])
            if r["planner"] == planner and all(str(setting.get(k)) == v for k, v in where.items()):
                rows[int(r["seed"])] = r
    if len(rows) < 2:
        raise SystemExit(f"{spec}: {len(rows)} matching episodes in {run}/episodes.csv (need >= 2)")
    return rows


def describe(rows: dict) -> dict:
    """Mean return with 95 % t-interval, mean steps, step-weighted decision seconds (first episode dropped)."""
    ret = np.array([float(r["return"]) for r in rows.values()])
    n = len(ret)
    mean, low, high = t_interval(ret)
    later = list(rows.values())[1:]
    steps = np.array([int(r["steps"]) for r in later])
    sec = np.array([float(r["mean_decision_seconds"]) for r in later])
    sims = np.array([float(r["simulations"]) for r in later])
    dec_s = float((sec * steps).sum() / steps.sum())
    sims_per_dec = float((sims * steps).sum() / steps.sum())
    return {
        "n": n,
        "mean": mean,
        "ci95": [low, high],
        "mean_steps": float(np.mean([int(r["steps"]) for r in rows.values()])),
        "decision_seconds": dec_s,
        "simulations_per_decision": sims_per_dec,
        "simulations_per_second": sims_per_dec / dec_s if dec_s > 0 else None,
        "failures": int(sum(r["failed"] == "True" for r in rows.values())),
        "engines": sorted({r["engine"] for r in rows.values()}),
    }


def compare(a: dict, b: dict, margin_frac: float) -> dict:
    """Paired A − B on the common seeds: mean, 95 % t-interval, TOST at 5 % with margin_frac·|mean B|."""
    seeds = sorted(set(a) & set(b))
    if len(seeds) < 2:
        raise SystemExit(f"only {len(seeds)} common seeds")
    d = np.array([float(a[s]["return"]) - float(b[s]["return"]) for s in seeds])
    mean_b = float(np.mean([float(b[s]["return"]) for s in seeds]))
    n = len(d)
    sem = float(d.std(ddof=1) / math.sqrt(n))
    mean, low, high = t_interval(d)
    margin = margin_frac * abs(mean_b)
    t = tost(d, margin=margin, alpha=0.05)
    return {
        "n": n,
        "mean": mean,
        "ci95": [low, high],
        "sem": sem,
        "mean_b": mean_b,
        "identical_pairs": int((d == 0).sum()),
        "margin": margin,
        "margin_rule": f"{margin_frac:g} x |mean return of B| = {margin_frac:g} x {abs(mean_b):.4f}",
        "tost": {
            "p_lower": t.p_lower,
            "p_upper": t.p_upper,
            "p": t.p,
            "ci90": [t.ci_low, t.ci_high],
            "alpha": t.alpha,
            "equivalent": t.equivalent,
        },
        # H0: mu <= -margin (A worse than B by the margin or more): the one-sided half of the TOST
        "non_inferior": bool(t.p_lower < 0.05),
        "a_better": bool(low > 0),
        "b_better": bool(high < 0),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--domain", required=True)
    ap.add_argument("--out", required=True, help="folder for <domain>_summary.json and <domain>_paired.json")
    ap.add_argument("--arm", action="append", required=True, help="NAME=RUN_DIR:planner@key=value,...")
    ap.add_argument("--compare", nargs=3, action="append", default=[], metavar=("A", "B", "LABEL"))
    ap.add_argument("--margin", type=float, default=0.02, help="TOST margin as a share of |mean return of B|")
    ap.add_argument("--note", action="append", default=[], help="free text stored in the summary")
    args = ap.parse_args(argv)
    arms, specs = {}, {}
    for text in args.arm:
        name, _, spec = text.partition("=")
        arms[name], specs[name] = load_arm(spec), spec
    summary = {
        "domain": args.domain,
        "command": " ".join(["python -m hybridsa.experiments.hundredth", *(sys.argv[1:] if argv is None else argv)]),
        "notes": args.note,
        "arms": {k: dict(describe(v), source=specs[k]) for k, v in arms.items()},
    }
    paired = {"domain": args.domain, "margin_frac": args.margin, "comparisons": []}
    for a, b, label in args.compare:
        c = dict(compare(arms[a], arms[b], args.margin), a=a, b=b, label=label)
        paired["comparisons"].append(c)
        print(
            f"{label}: {a} - {b} = {c['mean']:+.3f} [{c['ci95'][0]:+.3f}, {c['ci95'][1]:+.3f}] n={c['n']}; "
            f"margin {c['margin']:.3f}: TOST p={c['tost']['p']:.3g} ({'equivalent' if c['tost']['equivalent'] else 'not equivalent'}), "
            f"non-inferiority p={c['tost']['p_lower']:.3g}"
        )
    for k, s in summary["arms"].items():
        print(
            f"{k}: {s['mean']:.3f} [{s['ci95'][0]:.3f}, {s['ci95'][1]:.3f}] n={s['n']}, "
            f"{1e3 * s['decision_seconds']:.3f} ms/decision, {s['simulations_per_decision']:.0f} sims/decision, "
            f"{s['simulations_per_second'] or 0:,.0f} sims/s"
        )
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / f"{args.domain}_summary.json").write_text(json.dumps(summary, indent=1) + "\n")
    (out / f"{args.domain}_paired.json").write_text(json.dumps(paired, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
