"""hybridsa.experiments.scoreboard group ``guided`` and benchmarks/peers/export_guided.py."""

from pathlib import Path

import pytest

from hybridsa.experiments import scoreboard as sb
from hybridsa.learn.checkpoint import load_checkpoint, save_checkpoint
from tests.eval_modules import load_benchmark as _load

_ROOT = Path(__file__).resolve().parents[2]


def _run_payload(trained: bool) -> dict:
    tc = {"targets": "auto", "selfplay_episodes": 8, "selfplay_budget": 100, "lr": 0.003, "optimizer_only": 1}
    return {
        "meta": {"domain": "tiger_60"},
        "net": {"w": [1.0]},
        "optimizer": {"big": list(range(100))},
        "buffer": {"rows": list(range(100))},
        "trained": trained,
        "iteration": 3,
        "config": {"trainer": tc, "net": {"hidden": 8}},
    }


def test_export_keeps_net_and_meta_only(tmp_path):
    exp = _load("export_guided")
    save_checkpoint(tmp_path / "run.pt", _run_payload(True))
    exp.main([str(tmp_path / "run.pt"), str(tmp_path / "small.pt"), "--seconds", "12.5"])
    small = load_checkpoint(tmp_path / "small.pt")
    assert set(small) == {"meta", "net", "train"}
    assert small["train"]["iterations"] == 3 and small["train"]["seconds"] == 12.5
    assert "optimizer_only" not in small["train"]["trainer"] and small["train"]["net"] == {"hidden": 8}


def test_export_refuses_an_untrained_run(tmp_path):
    exp = _load("export_guided")
    save_checkpoint(tmp_path / "run.pt", _run_payload(False))
    with pytest.raises(SystemExit, match="no training iteration"):
        exp.main([str(tmp_path / "run.pt"), str(tmp_path / "small.pt"), "--seconds", "1"])


def test_guided_row_runs_the_committed_tiger_net_compiled():
    (row,) = sb.rows_for("tiger60", "guided", 2, budgets=[20])
    assert row["episodes"] == 2 and row["engines"] == ["compiled"] and row["sims_per_decision"] == 20
    assert row["train_iterations"] == 6 and row["train_seconds"] > 0
    assert row["planner"] == "guided (trained net)" and row["mean_steps"] == 60


def test_guided_row_names_another_checkpoint():
    (row,) = sb.rows_for("tiger60", "guided", 2, budgets=[10], checkpoint=str(sb.OUT / "guided_tiger60.pt"))
    assert row["planner"] == "guided (trained net, guided_tiger60)" and row["episodes"] == 2
