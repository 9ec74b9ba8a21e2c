"""The issue #17 domain YAMLs build their problems, and the θ baseline planner configs build and plan."""

from __future__ import annotations

import pathlib

import pytest
from hydra.utils import instantiate
from omegaconf import OmegaConf

CONF = pathlib.Path(__file__).resolve().parents[2] / "conf"


@pytest.mark.parametrize(
    "name", ["seagrid_gyre", "seagrid_strait", "grid5_hard", "weather", "sa_simplex", "lincomb_41"]
)
def test_domain_yaml_builds(name):
    cfg = OmegaConf.load(CONF / "domain" / f"{name}.yaml")
    problem = instantiate(cfg.factory)
    assert problem.name == cfg.name
    assert problem.max_steps >= 1 and problem.prior is not None


def test_baseline_planner_configs_build_and_are_budgetless():
    from hybridsa.runs.build_planner import build_planner, uses_budget

    problem = instantiate(OmegaConf.load(CONF / "domain" / "lincomb_41.yaml").factory)
    for name in ("theta_blind", "clairvoyant"):
        cfg = OmegaConf.load(CONF / "planner" / f"{name}.yaml")
        assert not uses_budget(cfg)
        planner = build_planner(cfg, problem, seed=0)
        if hasattr(planner, "observe_truth"):
            planner.observe_truth(problem.sample_hidden(None))
        planner.reset()
        assert planner.plan(problem.initial_state).action in problem.model.actions(problem.initial_state)
