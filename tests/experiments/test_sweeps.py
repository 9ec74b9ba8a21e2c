"""Sweeps through Hydra launchers (joblib locally, submitit_local as the cluster path) and merging."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from hybridsa.experiments.merge import merge_runs

REPO = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize(
    "launcher",
    [
        ["hydra/launcher=joblib", "hydra.launcher.n_jobs=2"],
        ["hydra/launcher=submitit_local", "hydra.launcher.timeout_min=5"],
    ],
)
def test_sweep_runs_and_merges(tmp_path, launcher):
    sweep = tmp_path / "sweep"
    cmd = [
        sys.executable,
        str(REPO / "eval/evaluate.py"),
        "-m",
        *launcher,
        "planner.budget=10,50",
        "eval.episodes=2",
        "eval.progress=false",
        f"hydra.sweep.dir={sweep}",
    ]
    proc = subprocess.run(cmd, check=False, capture_output=True, text=True, timeout=240, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert len(list(sweep.glob("*/episodes.csv"))) == 2
    summary = merge_runs(sweep)
    got = {(r["planner"], json.dumps(r["setting"])) for r in summary["rows"]}
    assert ("pomcp", '{"budget": 10}') in got and ("pomcp", '{"budget": 50}') in got
    # Baselines ran in both jobs with the same seeds: kept once.
    assert all(r["n"] == 2 for r in summary["rows"])
    assert (sweep / "merged" / "tiger.png").exists()


def test_merge_refuses_conflicting_runs(tmp_path):
    from hybridsa.experiments.results import EpisodesFile

    row = {
        "experiment": "e",
        "domain": "d",
        "planner": "p",
        "belief": "b",
        "setting": "{}",
        "seed": 0,
        "return": 1.0,
        "steps": 1,
        "failed": False,
        "mean_decision_seconds": 0.1,
        "simulations": 1,
        "engine": "python",
        "reinvigorations": 0,
        "deprivations": 0,
        "update_seconds": 0.0,
        "sampling_seconds": 0.0,
    }
    EpisodesFile(tmp_path / "a" / "episodes.csv").append(row)
    EpisodesFile(tmp_path / "b" / "episodes.csv").append(dict(row, **{"return": 2.0}))
    with pytest.raises(ValueError, match="differs between runs"):
        merge_runs(tmp_path)
