"""Thesis Ch.6 Fig. 3a-c and the paired table of its findings, from an eval run of ``experiment=ch6_uav``.

Each panel compares one cont-MOMDP policy with the BA-MOMDP against the world's ``n_t``:
(a) ``n_m = n_t``, (b) ``n_m = 2``, (c) ``n_m = 9``; points are mean returns with 95% intervals
(from summary.json).  The findings are judged on *paired* differences: every planner meets
the same worlds for the same seed (common random numbers), so the per-seed difference of two
returns has a much smaller spread than either return.
"""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

BA = "ba_momdp"
PANELS = (("a", "cont_momdp_nt", "n_m = n_t"), ("b", "cont_momdp_n2", "n_m = 2"), ("c", "cont_momdp_n9", "n_m = 9"))

# (panel, planner A, planner B, relation, n_t values, the seed's words)
CLAIMS = (
    ("a", "cont_momdp_nt", BA, ">", (2, 3), "low n_t: cont-MOMDP (n_m = n_t) outperforms the BA-MOMDP"),
    ("a", "cont_momdp_nt", BA, "~", (6, 7, 8, 9), "higher n_t: the BA-MOMDP learns and performs similarly"),
    ("b", "cont_momdp_n2", BA, ">", (2, 3), "n_t = 2, 3: cont-MOMDP (n_m = 2) outperforms the BA-MOMDP"),
    ("b", BA, "cont_momdp_n2", ">", (4, 5, 6, 7, 8, 9), "n_t > 3: the BA-MOMDP outperforms cont-MOMDP (n_m = 2)"),
    ("c", BA, "cont_momdp_n9", ">", (2, 3, 4), "n_t < 5: the BA-MOMDP outperforms cont-MOMDP (n_m = 9)"),
    ("c", BA, "cont_momdp_n9", "~", (6, 7, 8, 9), "n_t > 5: the two perform similarly"),
)


def _by_nt(summary: dict) -> dict:
    out: dict = defaultdict(dict)
    for row in summary["rows"]:
        if "n_t" in row["setting"]:
            out[row["planner"]][float(row["setting"]["n_t"])] = row
    return out


def draw_panels(summary: dict, out_dir: str | Path, prefix: str = "ch6_uav") -> list[Path]:
    """Write ``<prefix>_fig3{a,b,c}.png``: mean return ± 95% interval against n_t.

    Returns:
        the three PNG paths.
    """
    rows, paths = _by_nt(summary), []
    for tag, cont, label in PANELS:
        fig, ax = plt.subplots(figsize=(5.5, 4))
        for name, lab, off in ((cont, f"cont-MOMDP ({label})", -0.06), (BA, "BA-MOMDP", 0.06)):
            pts = sorted(rows.get(name, {}).items())
            if not pts:
                continue
            xs = np.array([x for x, _ in pts]) + off
            ys = [r["mean"] for _, r in pts]
            err = [[r["mean"] - r["ci95_low"] for _, r in pts], [r["ci95_high"] - r["mean"] for _, r in pts]]
            ax.errorbar(xs, ys, yerr=err, marker="o", capsize=3, label=lab)
        ax.set_xlabel("n_t (world: average tasks to tiredness)")
        ax.set_ylabel("mean return (-petrol), 95% CI")
        ax.set_title(f"({tag}) cont-MOMDP with {label} vs BA-MOMDP")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        path = Path(out_dir) / f"{prefix}_fig3{tag}.png"
        fig.savefig(path, dpi=120)
        plt.close(fig)
        paths.append(path)
    return paths


def paired_differences(rows: list[dict], a: str, b: str) -> dict[float, tuple[float, float, float, int]]:
    """Per n_t: mean of ``return_a - return_b`` over the seeds both ran, with a 95% t-interval
    (:func:`hybridsa.experiments.paired.paired` indexed by ``n_t``).

    Args:
        rows: episodes.csv rows (``planner``, ``setting`` JSON, ``seed``, ``return``).

    Returns:
        ``{n_t: (mean, ci_low, ci_high, pairs)}``.
    """
    from hybridsa.experiments.paired import paired

    return {float(p["x"]): (p["mean"], p["lo"], p["hi"], p["n"]) for p in paired(rows, a, b, "n_t")}


def findings(rows: list[dict]) -> list[dict]:
    """Each thesis claim at each of its n_t: the paired difference A - B (no verdict: the README's F10 row judges
    these from the committed episodes, with the margins and controls of docs/findings.yaml)."""
    out = []
    for panel, a, b, rel, nts, words in CLAIMS:
        diffs = paired_differences(rows, a, b)
        points = []
        for nt in nts:
            if float(nt) in diffs:
                m, lo, hi, n = diffs[float(nt)]
                points.append({"n_t": nt, "diff": m, "ci95": (lo, hi), "pairs": n})
        out.append({"panel": panel, "a": a, "b": b, "relation": rel, "claim": words, "points": points})
    return out


def findings_markdown(found: list[dict]) -> str:
    """A Markdown table of :func:`findings` (one line per claim and n_t): an output to read, never a source."""
    lines = [
        "| panel | thesis claim | n_t | A − B (paired mean, 95% CI) | pairs |",
        "| --- | --- | --- | --- | --- |",
    ]
    for f in found:
        rel = "A > B" if f["relation"] == ">" else "A ≈ B"
        for p in f["points"]:
            lo, hi = p["ci95"]
            lines.append(
                f"| {f['panel']} | {f['claim']} (A = {f['a']}, B = {f['b']}, {rel}) | {p['n_t']} | "
                f"{p['diff']:+.1f} [{lo:+.1f}, {hi:+.1f}] | {p['pairs']} |"
            )
    lines += ["", "Verdicts: the README's findings row F10 (docs/findings.yaml), from the same episodes."]
    return "\n".join(lines) + "\n"
