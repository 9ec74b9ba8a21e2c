"""The PPO baseline: the batched env passes torchrl's spec check and resets only the copies asked;
a short PPO run writes a checkpoint whose policy plays legal actions; wrong checkpoints are refused."""

import logging

import numpy as np
import pytest
import torch

pytest.importorskip("torchrl")
from tensordict import TensorDict
from torchrl.envs.utils import check_env_specs

from hybridsa.domains.rocksample import make_rocksample_problem
from hybridsa.domains.tiger import LISTEN, make_tiger_problem
from hybridsa.envs.batched_env import BatchedBeliefEnv
from hybridsa.envs.ppo import PPOConfig, PPOPlanner, mlp, ppo_policy, train_ppo
from hybridsa.learn.checkpoint import CheckpointError
from hybridsa.runs.episodes import run_episode

logging.getLogger("torchrl").setLevel(logging.WARNING)


@pytest.mark.parametrize(
    "make", [lambda: make_tiger_problem(max_steps=5), lambda: make_rocksample_problem(5, 3, max_steps=6)]
)
def test_batched_env_specs(make):
    check_env_specs(BatchedBeliefEnv(make(), 3, seed=0), seed=0)


def test_partial_reset_restarts_only_the_masked_copies():
    env = BatchedBeliefEnv(make_tiger_problem(max_steps=5), 2, seed=0)
    env.reset()
    env.step(TensorDict({"action": torch.tensor([LISTEN, LISTEN])}, batch_size=[2]))
    assert env._t == [1, 1]
    before = env._b[1]
    env._reset(TensorDict({"_reset": torch.tensor([[True], [False]])}, batch_size=[2]))
    assert env._t == [0, 1] and env._b[1] is before


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    """One short PPO run on Tiger (one batch of 128 frames, one epoch), its checkpoint on disk."""
    p = make_tiger_problem(max_steps=6)
    ckpt = tmp_path_factory.mktemp("ppo") / "ppo.pt"
    cfg = PPOConfig(frames=128, frames_per_batch=128, n_envs=4, minibatch=64, epochs=1)
    return p, ckpt, train_ppo(p, cfg, seed=0, path=ckpt, log=None)


def test_ppo_checkpoint_round_trip(trained):
    p, ckpt, payload = trained
    assert payload["train"]["frames"] == 128 and len(payload["train"]["batch_return"]) == 1
    planner = ppo_policy(p, 0, None, str(ckpt))
    res = run_episode(p, planner, None, seed=1)
    assert res.steps == 6 and np.isfinite(res.ret)
    # the update changed the actor: its weights differ from the initial ones (same seed, same sizes)
    torch.manual_seed(0)
    init = mlp(payload["obs_dim"], tuple(payload["hidden"]), payload["num_actions"]).state_dict()
    assert any(not torch.equal(payload["actor"][k], init[k]) for k in init)


def test_ppo_checkpoint_for_another_problem_is_refused(trained):
    _p, _ckpt, payload = trained
    other = make_rocksample_problem(5, 3, max_steps=6)
    with pytest.raises(CheckpointError, match="trained on"):
        PPOPlanner(other, payload)
    with pytest.raises(CheckpointError, match="not a PPO"):
        PPOPlanner(_p, {"kind": "guided"})


def test_config_errors():
    with pytest.raises(ValueError, match="frames >= frames_per_batch"):
        PPOConfig(frames=10, frames_per_batch=100)


def test_committed_ppo_config_builds_and_plays():
    """conf/planner/ppo_tiger60.yaml + conf/domain/tiger_60.yaml load the committed checkpoint."""
    from pathlib import Path

    from hydra import compose, initialize_config_dir
    from hydra.utils import instantiate

    from hybridsa.experiments.config import register_configs
    from hybridsa.runs.build_planner import build_planner, uses_budget

    register_configs()

    root = Path(__file__).resolve().parents[2]
    with initialize_config_dir(version_base="1.3", config_dir=str(root / "conf")):
        cfg = compose(
            "eval",
            overrides=[
                "domain=tiger_60",
                "planner=ppo_tiger60",
                f"planner.factory.checkpoint={root}/results/standard_problems/ppo_tiger60.pt",
            ],
        )
    problem = instantiate(cfg.domain.factory)
    assert not uses_budget(cfg.planner)
    res = run_episode(problem, build_planner(cfg.planner, problem, seed=0), None, seed=0)
    assert res.steps == 60
