"""Every shipped experiment runs: one short episode of every row, on backend=auto and on backend=python where the row
lowers (hybridsa/experiments/smoke.py).  An experiment whose net is not committed gets a tiny net trained here."""

from __future__ import annotations

from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

from hybridsa.experiments.smoke import (
    CONF_DIR,
    SmokeFailure,
    compose_experiment,
    experiment_names,
    needs_net,
    smoke_experiment,
)
from hybridsa.learn.config import register_train_configs
from hybridsa.learn.trainer import train

TINY_TRAINING = [
    "trainer.iterations=1",
    "trainer.updates_per_iteration=20",
    "trainer.selfplay_episodes=1",
    "trainer.selfplay_budget=10",
    "trainer.eval_episodes=1",
    "trainer.eval_budget=5",
    "trainer.progress=false",
    "trainer.batch_size=16",
    "trainer.buffer_capacity=500",
]


@pytest.fixture(scope="module")
def tiny_nets(tmp_path_factory):
    """``net_for(cfg)``: a tiny net for ``cfg``'s domain, trained once per domain (belief_at as the main planner's)."""
    register_train_configs()
    nets = {}

    def net_for(cfg) -> Path:
        domain = cfg.domain.name
        if domain not in nets:
            out = tmp_path_factory.mktemp(f"net_{domain}")
            belief_at = (cfg.planner.factory or {}).get("belief_at", "node")
            with initialize_config_dir(version_base="1.3", config_dir=str(CONF_DIR)):
                tcfg = compose(
                    "train",
                    overrides=[
                        f"domain={domain}",
                        f"trainer.belief_at={belief_at}",
                        "trainer.targets=selfplay",
                        *TINY_TRAINING,
                    ],
                )
            train(tcfg, out)
            nets[domain] = out / "checkpoint.pt"
        return nets[domain]

    return net_for


@pytest.mark.parametrize("name", experiment_names())
def test_every_row_of_the_experiment_runs(name, tiny_nets, smoke_log):
    cfg = compose_experiment(name)
    overrides = ()
    if needs_net(cfg) and not Path(cfg.checkpoint).exists():
        assert not str(cfg.checkpoint).startswith(str(CONF_DIR.parent / "results")), (
            f"{name} names a committed net that is not in the repository: {cfg.checkpoint}"
        )
        overrides = (f"checkpoint={tiny_nets(cfg)}",)
    rows = smoke_experiment(name, overrides)
    smoke_log.extend(rows)
    ran = {r.row for r in rows if r.backend == "auto"}
    assert "planner" in ran and ran >= {f"baselines.{k}" for k in cfg.baselines}
    assert {r.row for r in rows if r.backend == "python"} == {r.row for r in rows if r.engine == "compiled"}


def test_a_crashing_row_is_named(tmp_path):
    """The control: a row that crashes fails the smoke run, naming the experiment and the row."""
    with pytest.raises(SmokeFailure, match=r"experiment 'tiger', row baselines.random .*backend=auto"):
        smoke_experiment("tiger", ("+baselines.random.factory.no_such_argument=1",))
