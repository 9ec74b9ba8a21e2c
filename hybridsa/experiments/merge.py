"""Merge the run directories of a Hydra sweep (``-m``) into one episodes.csv, summary and figure.

Each job of a sweep writes its own run directory.  Jobs of one sweep often share baselines
(every job re-runs the fixed policies with the same seeds); those rows are identical and are
kept once.  Two rows with the same key but different results mean the jobs were not the same
experiment, and the merge refuses.
"""

from __future__ import annotations

import json
from pathlib import Path

from hybridsa.experiments.figures import plot_summary
from hybridsa.experiments.results import COLUMNS, EpisodesFile, add_regret, episode_key, summarise, write_summary

_RESULT_COLUMNS = ("return", "steps", "failed")


def merge_runs(sweep_dir: str | Path, out_dir: str | Path | None = None) -> dict:
    """Merge every ``<sweep_dir>/**/episodes.csv`` into ``out_dir`` (default ``<sweep_dir>/merged``).

    Returns:
        the merged summary (also written as summary.json, with the figure beside it).

    Raises:
        FileNotFoundError: no run directory with an episodes.csv under ``sweep_dir``.
        ValueError: runs of different experiments, or the same episode with different results.
    """
    sweep_dir = Path(sweep_dir)
    out = Path(out_dir) if out_dir is not None else sweep_dir / "merged"
    runs = sorted(p.parent for p in sweep_dir.rglob("episodes.csv") if out not in p.parents)
    if not runs:
        raise FileNotFoundError(f"no episodes.csv under {sweep_dir}")
    merged: dict[tuple, dict] = {}
    experiments, plot, references = set(), {}, []
    for run_dir in runs:
        for row in EpisodesFile(run_dir / "episodes.csv").rows:
            key = (row["domain"], *episode_key(row["planner"], row["setting"], row["seed"]))
            old = merged.get(key)
            if old is not None and any(old[c] != row[c] for c in _RESULT_COLUMNS):
                raise ValueError(f"episode {key} differs between runs (e.g. {run_dir}): not one experiment")
            merged.setdefault(key, row)
            experiments.add(row["experiment"])
        summ = run_dir / "summary.json"
        if summ.exists():
            data = json.loads(summ.read_text())
            plot = plot or data.get("plot", {})
            for ref in data.get("reference", []):
                if ref not in references:
                    references.append(ref)
    if len(experiments) != 1:
        raise ValueError(f"runs under {sweep_dir} belong to several experiments: {sorted(experiments)}")
    (exp,) = experiments
    out.mkdir(parents=True, exist_ok=True)
    target = out / "episodes.csv"
    if target.exists():
        target.unlink()
    episodes = EpisodesFile(target)
    for key in sorted(merged):
        row = merged[key]
        episodes.append({c: row[c] for c in COLUMNS})
    summary = summarise(episodes.rows, exp)
    summary["plot"] = plot
    summary["merged_from"] = [str(r) for r in runs]
    if references:
        add_regret(summary, references, episodes.rows)
    write_summary(out / "summary.json", summary)
    plot_summary(summary, out / f"{exp}.png")
    return summary
