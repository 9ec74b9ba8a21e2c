"""Guided search at 100 simulations against pure search at 10⁴, judged against a margin that is a share of the headroom.

The table of the README's F15 row on fresh seeds (results/learned/hundredth_fresh/): for each domain one run with three
arms on the same seeds (guided at 100 simulations, pure POMCP at 100 and at 10⁴; the command is in that folder's
README). The margin is 2 % of the headroom, the mean return of pure search at 10⁴ minus at 100 on the common seeds,
not 2 % of |return| (a margin larger than what search effort buys cannot fail). Each row also judges the control,
pure search at 100 against pure at 10⁴, by the same one-sided test with the same margin: where the control passes,
the margin cannot tell the budgets apart, and the row reads "cannot tell".

    python -m hybridsa.experiments.hundredth_headroom [--dir results/learned/hundredth_fresh]
    # -> DIR/table.md, from DIR/<domain>/episodes.csv.gz (the findings table recomputes the same from the episodes)
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from hybridsa.experiments.equivalence import tost
from hybridsa.experiments.paired import arm_returns
from hybridsa.experiments.repo import REPO_ROOT
from hybridsa.experiments.results import atomic_write_text

#: the share of the headroom that is the margin
SHARE = 0.02
_GUIDED, _SMALL = "pomcp_guided@budget=100", "pomcp_same@budget=100"
#: domain label -> (folder under --dir, guided arm, pure at 100, pure at 10^4)
DOMAINS = {
    "Ch.4 uav_h12": ("uav_h12", _GUIDED, _SMALL, "pomcp@budget=10000"),
    "Tag": ("tag", _GUIDED, _SMALL, "pomcp@budget=10000"),
    "Ch.5 sa_simplex": ("sa_simplex", _GUIDED, _SMALL, "pomcp_100x@budget=10000"),
    "Ch.7 seq_3x10 (lookahead)": ("seq_3x10", "net_lookahead", _SMALL, "pomcp_100x@budget=10000"),
    "Ch.6 uav_continuous": ("uav_continuous", _GUIDED, _SMALL, "pomcp_100x@budget=10000"),
    "Ch.6 uav_continuous_wide": ("uav_continuous_wide", _GUIDED, _SMALL, "pomcp_100x@budget=10000"),
    "Ch.6 uav_continuous_wide6": ("uav_continuous_wide6", _GUIDED, _SMALL, "pomcp_100x@budget=10000"),
    "Ch.6 uav_continuous_ba": ("uav_continuous_ba", _GUIDED, _SMALL, "pomcp_100x@budget=10000"),
}


def judge(rows: list[dict], guided: str, small: str, large: str, share: float = SHARE) -> dict:
    """One domain: the paired differences guided − large and small − large on the seeds all three arms ran, the
    margin ``share`` × |mean(large) − mean(small)|, and each one's one-sided non-inferiority test at 5 %.

    Returns a dict with ``n``, the three means, ``headroom``, ``margin``, ``guided`` and ``control`` (each
    ``{mean, lo, hi, p}``: the 95 % t-interval and the one-sided p of H0 "worse by the margin or more") and
    ``verdict``: "non-inferior", "not shown", "worse" (interval below −margin) or "cannot tell" (the control passes).
    """
    g, s, big = (arm_returns(rows, arm) for arm in (guided, small, large))
    seeds = sorted(set(g) & set(s) & set(big))
    if len(seeds) < 2:
        raise KeyError(f"only {len(seeds)} seeds common to {guided}, {small} and {large}")
    G, S, L = (np.array([arm[k] for k in seeds]) for arm in (g, s, big))
    headroom = float(L.mean() - S.mean())
    margin = share * abs(headroom)
    out = {"n": len(seeds), "means": [float(G.mean()), float(S.mean()), float(L.mean())], "headroom": headroom}
    out["margin"] = margin
    for name, d in (("guided", G - L), ("control", S - L)):
        t = tost(d, margin=margin) if margin > 0 else None
        half = float(np.std(d, ddof=1) / np.sqrt(len(d))) * _t975(len(d) - 1)
        out[name] = {"mean": float(d.mean()), "lo": float(d.mean() - half), "hi": float(d.mean() + half)}
        out[name]["p"] = t.p_lower if t is not None else 1.0
    passes = {k: out[k]["p"] < 0.05 for k in ("guided", "control")}
    if passes["control"]:
        out["verdict"] = "cannot tell"
    elif passes["guided"]:
        out["verdict"] = "non-inferior"
    else:
        out["verdict"] = "worse" if out["guided"]["hi"] < -margin else "not shown"
    return out


def _t975(df: int) -> float:
    from scipy import stats

    return float(stats.t.ppf(0.975, df))


def _p(p: float) -> str:
    return "< 0.001" if p < 0.001 else f"{p:.3f}"


def table(folder: Path) -> str:
    """The markdown table of every domain whose episodes are in ``folder``."""
    from hybridsa.experiments.findings import Sources

    src = Sources(folder)
    lines = [
        (
            "| domain | pairs | guided @100 | pure @100 | pure @10⁴ | headroom | margin (2 %) | guided − pure @10⁴ | p | "
            "control: pure @100 − pure @10⁴ | p | verdict |"
        ),
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for label, (sub, guided, small, large) in DOMAINS.items():
        path = f"{sub}/episodes.csv.gz"
        if not (folder / path).is_file():
            continue
        r = judge(src.episode_rows(path), guided, small, large)
        g, c = r["guided"], r["control"]
        lines.append(
            f"| {label} | {r['n']} | {r['means'][0]:.3f} | {r['means'][1]:.3f} | {r['means'][2]:.3f} | "
            f"{r['headroom']:+.3f} | {r['margin']:.3f} | {g['mean']:+.3f} [{g['lo']:+.3f}, {g['hi']:+.3f}] | "
            f"{_p(g['p'])} | {c['mean']:+.3f} [{c['lo']:+.3f}, {c['hi']:+.3f}] | {_p(c['p'])} | {r['verdict']} |"
        )
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dir", type=Path, default=REPO_ROOT / "results" / "learned" / "hundredth_fresh")
    args = ap.parse_args(argv)
    text = table(args.dir)
    atomic_write_text(args.dir / "table.md", text)
    print(text, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
