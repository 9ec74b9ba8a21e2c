"""The thesis-protocol SLURM launcher config composes (it cannot be submitted here)."""

from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from hybridsa.experiments.cli import _warn_renamed_launcher
from hybridsa.experiments.config import register_configs

CONF = str(Path(__file__).resolve().parents[2] / "conf")
register_configs()


def test_slurm_thesis_launcher_composes_with_the_fig2_protocol():
    with initialize_config_dir(version_base="1.3", config_dir=CONF):
        cfg = compose(
            "eval",
            overrides=[
                "hydra/launcher=slurm_thesis",
                "hydra.launcher.partition=p",
                "experiment=ch4_uav_fig2",
                "eval.episodes=2000",
                "planner.budget=[10000,100000,1000000,3000000]",
            ],
            return_hydra_config=True,
        )
    launcher = cfg.hydra.launcher
    assert launcher._target_.endswith("SlurmLauncher")
    assert launcher.timeout_min == 2880 and launcher.cpus_per_task == 16 and launcher.partition == "p"
    assert list(cfg.planner.budget) == [10000, 100000, 1000000, 3000000]


def test_a_protocol_is_split_into_jobs_by_sweeping_the_experiment_sweep_itself():
    # The launcher's commands give each job one dict for experiment.sweep; the experiment's own sweep
    # would otherwise override a command-line value of the same key and every job would run all of it.
    from hydra.core.override_parser.overrides_parser import OverridesParser

    job_values = list(
        OverridesParser.create()
        .parse_override("experiment.sweep={domain.factory.n_t:[2]},{domain.factory.n_t:[3]}")
        .sweep_string_iterator()
    )
    assert job_values == ["{domain.factory.n_t:[2]}", "{domain.factory.n_t:[3]}"]
    with initialize_config_dir(version_base="1.3", config_dir=CONF):
        cfg = compose(
            "eval",
            overrides=[
                "hydra/launcher=slurm_thesis",
                "hydra.launcher.partition=p",
                "experiment=ch6_uav",
                "planner.budget=200000",
                f"experiment.sweep={job_values[1]}",
            ],
        )
    assert dict(cfg.experiment.sweep) == {"domain.factory.n_t": [3]}


def test_the_old_launcher_name_composes_the_same_and_warns():
    def launcher(name):
        with initialize_config_dir(version_base="1.3", config_dir=CONF):
            return compose(
                "eval", overrides=[f"hydra/launcher={name}", "hydra.launcher.partition=p"], return_hydra_config=True
            )

    old, new = launcher("slurm_seed"), launcher("slurm_thesis")
    assert OmegaConf.to_container(old.hydra.launcher) == OmegaConf.to_container(new.hydra.launcher)
    with pytest.warns(FutureWarning, match="slurm_seed is renamed hydra/launcher=slurm_thesis"):
        _warn_renamed_launcher(old)
