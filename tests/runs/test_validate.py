"""Budgets and numeric keys are validated right after composition, before anything runs."""

import subprocess
import sys
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

from hybridsa.experiments.config import register_configs
from hybridsa.learn.config import register_train_configs
from hybridsa.runs.validate import ConfigError, parse_budget, validate_config

ROOT = Path(__file__).resolve().parents[2]
CONF = str(ROOT / "conf")
register_configs()
register_train_configs()


def composed(name: str, overrides: list[str]):
    with initialize_config_dir(version_base="1.3", config_dir=CONF):
        return compose(name, overrides=overrides)


@pytest.mark.parametrize("value", [1, 1000, 0.05, [10, 0.5], (3,)])
def test_good_budgets_parse(value):
    assert parse_budget(value, "planner.budget") == list(value) if isinstance(value, list | tuple) else [value]


@pytest.mark.parametrize(
    "value, message",
    [
        (-5, "planner.budget: -5 simulations is not a budget"),
        (0, "planner.budget: 0 simulations"),
        (0.0, "planner.budget: 0.0 seconds"),
        (float("inf"), "planner.budget: inf seconds"),
        ("abc", "planner.budget: 'abc' is not a budget"),
        (True, "planner.budget: True is not a budget"),
        ([], "planner.budget: an empty list"),
        ([10, -1], r"planner.budget\[1\]: -1 simulations"),
    ],
)
def test_bad_budgets_name_the_key(value, message):
    with pytest.raises(ConfigError, match=message):
        parse_budget(value, "planner.budget")


@pytest.mark.parametrize(
    "override, message",
    [
        ("planner.budget=-5", "planner.budget: -5 simulations"),
        ("planner.budget=abc", "planner.budget: 'abc' is not a budget"),
        ("planner.budget=[10,0]", r"planner.budget\[1\]: 0 simulations"),
        ("eval.episodes=-1", "eval.episodes: -1 is out of range; it must be >= 1"),
        ("eval.workers=0", "eval.workers: 0 is out of range"),
        ("planner.settings.max_depth=0", "planner.settings.max_depth: 0 is out of range"),
        ("planner.settings.exploration=-1.0", "planner.settings.exploration: -1.0 is out of range"),
        ("baselines.exact.settings.root_chunk=0", "baselines.exact.settings.root_chunk: 0"),
    ],
)
def test_eval_config_rules(override, message):
    cfg = composed("eval", [override])
    with pytest.raises(ConfigError, match=message):
        validate_config(cfg)


def test_baseline_budget_none_follows_the_main_planner_and_defaults_pass():
    validate_config(composed("eval", ["experiment=ch5_grid5"]))  # bamcp_g: budget null
    validate_config(composed("eval", []))


@pytest.mark.parametrize(
    "override, message",
    [
        ("trainer.selfplay_budget=0", "trainer.selfplay_budget: 0 simulations"),
        ("trainer.eval_budget=abc", "trainer.eval_budget: 'abc' is not a budget"),
        ("trainer.iterations=0", "trainer.iterations: 0 is out of range"),
        ("trainer.lr=0.0", "trainer.lr: 0.0 is out of range; it must be > 0"),
        ("trainer.heldout_fraction=1.0", "trainer.heldout_fraction: 1.0 is out of range"),
    ],
)
def test_train_config_rules(override, message):
    cfg = composed("train", [override])
    with pytest.raises(ConfigError, match=message):
        validate_config(cfg)
    validate_config(composed("train", []))


def test_entry_point_refuses_before_running(tmp_path):
    """``python eval/evaluate.py planner.budget=-5`` fails naming the key, writing no episodes."""
    out = tmp_path / "run"
    res = subprocess.run(
        [sys.executable, str(ROOT / "eval" / "evaluate.py"), "planner.budget=-5", f"hydra.run.dir={out}"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        check=False,
    )
    assert res.returncode != 0
    assert "planner.budget: -5 simulations is not a budget" in res.stderr + res.stdout
    assert not (out / "episodes.csv").exists()


@pytest.mark.parametrize(
    "override, message",
    [
        ("planner.settings.selection=ucb2", "planner.settings.selection: 'ucb2' is not one of \\['ucb1', 'puct'\\]"),
        ("planner.settings.final=mean", "planner.settings.final: 'mean' is not one of"),
        ("backend=gpu", "backend: 'gpu' is not one of \\['auto', 'python', 'compiled'\\]"),
    ],
)
def test_choice_rules(override, message):
    with pytest.raises(ConfigError, match=message):
        validate_config(composed("eval", [override]))


def test_an_equal_time_run_warns_of_a_simulations_budget(tmp_path):
    """``planner.budget=5`` is 5 simulations; an equal-total-time run (the Ch.5 long points) wants seconds, 5.0. The
    CLI says so first (a warning: the behaviour snapshot replays those experiments at fixed simulation counts)."""
    import warnings

    from hybridsa.runs.validate import check_budgets

    with pytest.warns(UserWarning, match=r"planner.budget: 5 is 5 simulations.*for seconds give a float \(5.0\)"):
        check_budgets(composed("eval", ["experiment=ch5_grid5_hard_long", "planner.budget=5"]))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_budgets(composed("eval", ["experiment=ch5_grid5_hard_long", "planner.budget=5.0"]))
        check_budgets(composed("eval", ["experiment=tiger"]))  # simulations are fine where time is not compared


def test_a_factory_key_no_factory_takes_is_refused_naming_it():
    """Defect: ``planner=random`` in the scoreboard (whose main planner sets ``factory.backend``) failed inside an
    episode worker with ``TypeError: fixed_policy() got an unexpected keyword argument 'backend'``."""
    from hybridsa.runs.validate import check_planners

    swapped = ["experiment=scoreboard_tiger60", "planner=random", "planner.budget=null"]
    with pytest.raises(ConfigError) as err:
        check_planners(composed("eval", swapped))
    assert str(err.value).startswith(
        "planner.factory.backend, planner.factory.evaluator: hybridsa.planners.make.fixed_policy takes no argument "
        "'backend', 'evaluator' (it takes policy)"
    )
    removed = [*swapped, "~planner.factory.backend", "~planner.factory.evaluator"]
    check_planners(composed("eval", removed))  # the keys removed: accepted
    check_planners(composed("eval", ["experiment=scoreboard_tiger60"]))


def test_the_swapped_planner_leaves_no_run_directory(tmp_path):
    out = tmp_path / "run"
    args = ["experiment=scoreboard_tiger60", "planner=random", "planner.budget=null", f"hydra.run.dir={out}"]
    res = subprocess.run(
        [sys.executable, str(ROOT / "eval" / "evaluate.py"), *args],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        check=False,
    )
    assert res.returncode != 0 and "config error: planner.factory.backend, " in res.stderr + res.stdout
    assert not out.exists()
