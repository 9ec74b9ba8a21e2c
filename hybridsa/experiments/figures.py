"""Figures drawn from summary.json alone, so ``eval/figures.py RUN_DIR`` can redraw any run."""

from __future__ import annotations

import json
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def plot_summary(summary: dict, path: str | Path) -> Path:
    """Draw mean return with 95% intervals against the swept key of ``summary["plot"]["x"]``.

    Rows whose setting has the x key become lines (one per planner and per value of the other
    swept keys); rows without it (fixed policies, exact optimum) become horizontal bands.

    Returns:
        the PNG path written.
    """
    spec = {"x": "budget", "y": "return", "logx": True, "title": summary["experiment"]}
    spec.update(summary.get("plot", {}))
    xk, regret = spec["x"], spec["y"] == "regret"
    spec.setdefault("ylabel", "regret (V* - mean return)" if regret else "mean return")
    mean, lo, hi = ("regret", "regret_ci95_low", "regret_ci95_high") if regret else ("mean", "ci95_low", "ci95_high")
    lines: dict[str, list] = defaultdict(list)
    flats = []
    several = len({r.get("domain") for r in summary["rows"]}) > 1
    for row in summary["rows"]:
        setting = dict(row["setting"])
        if several:
            setting["domain"] = row["domain"]
        if xk in setting:
            x = setting.pop(xk)
            rest = ", ".join(f"{k}={v}" for k, v in sorted(setting.items()))
            lines[row["planner"] + (f" ({rest})" if rest else "")].append((x, row))
        else:
            flats.append(row)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for label, pts in sorted(lines.items()):
        pts.sort(key=lambda p: p[0])
        xs = [p[0] for p in pts]
        ys = [p[1][mean] for p in pts]
        err = [[p[1][mean] - p[1][lo] for p in pts], [p[1][hi] - p[1][mean] for p in pts]]
        ax.errorbar(xs, ys, yerr=err, marker="o", capsize=3, label=label)
    for i, row in enumerate(flats):
        if mean not in row:
            continue
        color = f"C{(len(lines) + i) % 10}"
        label = row["planner"] + (f" ({row['domain']})" if several else "")
        ax.axhline(row[mean], color=color, linestyle="--", label=label)
        if row["n"] > 1:
            ax.axhspan(row[lo], row[hi], color=color, alpha=0.15)
    refs = summary.get("reference", [])
    if regret and refs:
        ax.axhline(0.0, color="k", linewidth=1.5, label="exact optimum (regret 0)")
    elif len(refs) == 1 and not several:
        ax.axhline(refs[0]["value"], color="k", linewidth=1.5, label="exact optimum V*")
    if spec.get("logx") and lines:
        ax.set_xscale("log")
    ax.set_xlabel(spec.get("xlabel", xk))
    ax.set_ylabel(spec["ylabel"])
    ax.set_title(spec["title"])
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def redraw(run_dir: str | Path) -> Path:
    """Redraw ``<run_dir>/<experiment>.png`` from ``<run_dir>/summary.json``."""
    run_dir = Path(run_dir)
    summary = json.loads((run_dir / "summary.json").read_text())
    return plot_summary(summary, run_dir / f"{summary['experiment']}.png")
