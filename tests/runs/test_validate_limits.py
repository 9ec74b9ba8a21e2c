"""Budgets have a ceiling and planner settings must be finite: both refused right after composition, by key."""

from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

from hybridsa.experiments.config import register_configs
from hybridsa.runs.validate import (
    MAX_BUDGET_SECONDS,
    MAX_BUDGET_SIMULATIONS,
    ConfigError,
    parse_budget,
    validate_config,
)

CONF = str(Path(__file__).resolve().parents[2] / "conf")
register_configs()


def composed(overrides):
    with initialize_config_dir(version_base="1.3", config_dir=CONF):
        return compose("eval", overrides=overrides)


def test_the_ceilings_themselves_are_budgets():
    assert parse_budget([MAX_BUDGET_SECONDS, MAX_BUDGET_SIMULATIONS], "b") == [3600.0, 10**9]


@pytest.mark.parametrize(
    "override, message",
    [
        # defect: 1e9 is a float, so 10^9 seconds per decision, and the run hung
        ("planner.budget=1e9", r"planner.budget: 1000000000.0 seconds per decision is above the ceiling of 3600 s"),
        ("planner.budget=[10,3600.5]", r"planner.budget\[1\]: 3600.5 seconds per decision is above"),
        ("planner.budget=1000000001", r"planner.budget: 1000000001 simulations per decision is above the ceiling"),
        ("baselines.exact.budget=1e5", r"baselines.exact.budget: 100000.0 seconds"),
        # defect: exploration=inf was accepted
        ("planner.settings.exploration=inf", r"planner.settings.exploration: inf is not a finite number"),
        ("planner.settings.exploration=nan", r"planner.settings.exploration: nan is not a finite number"),
        ("baselines.exact.settings.exploration=-inf", r"baselines.exact.settings.exploration: -inf is not a finite"),
        ("planner.settings.discount=inf", r"planner.settings.discount: inf is not a finite number"),
    ],
)
def test_budget_ceilings_and_non_finite_settings_name_the_key(override, message):
    with pytest.raises(ConfigError, match=message):
        validate_config(composed([override]))


def test_non_finite_factory_constants_are_refused():
    """Factory kwargs are free-form (no schema field per key): every float under them must still be finite."""
    cfg = composed(["experiment=guided_vs_pure", "planner.factory.prior_mix=inf"])
    with pytest.raises(ConfigError, match=r"planner.factory.prior_mix: inf is not a finite number"):
        validate_config(cfg)
    validate_config(composed(["experiment=guided_vs_pure"]))
