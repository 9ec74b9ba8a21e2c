"""Bad input from a user: config keys and types, checkpoints, budgets and beliefs — each refused by name."""

import numpy as np
import pytest
import torch
from hydra import compose, initialize_config_dir
from hydra.errors import ConfigCompositionException

from hybridsa.beliefs.categorical import CategoricalBelief
from hybridsa.experiments.config import register_configs
from hybridsa.learn.checkpoint import CheckpointError, iteration_path, latest_valid, load_checkpoint, save_checkpoint
from hybridsa.learn.config import register_train_configs
from hybridsa.types import Budget
from tests.experiments.test_eval_pipeline import CONF

register_configs()
register_train_configs()


@pytest.mark.parametrize(
    "config,override,named",
    [
        ("eval", "planner.settings.max_depth=abc", "max_depth"),
        ("eval", "eval.episodes=many", "episodes"),
        ("eval", "planner.settings.no_such_key=1", "no_such_key"),
        ("eval", "domain=atlantis", "atlantis"),
        ("train", "trainer.lr=fast", "lr"),
        ("train", "trainer.no_such_key=1", "no_such_key"),
    ],
)
def test_bad_config_is_refused_by_name(config, override, named):
    with initialize_config_dir(version_base="1.3", config_dir=CONF), pytest.raises(ConfigCompositionException) as err:
        compose(config, overrides=[override])
    text = str(err.value) + str(err.value.__cause__)
    assert named in text


def test_corrupt_and_truncated_checkpoints_are_refused_with_fallback(tmp_path):
    folder = tmp_path / "ckpt"
    folder.mkdir()
    good = {"iteration": 1, "net": {"w": torch.ones(3)}}
    save_checkpoint(iteration_path(folder, 1), good)
    save_checkpoint(iteration_path(folder, 2), dict(good, iteration=2))
    newest = iteration_path(folder, 2)
    data = newest.read_bytes()
    newest.write_bytes(data[: len(data) // 2])  # truncated, as by a kill mid-write
    with pytest.raises(CheckpointError, match="truncated|corrupt"):
        load_checkpoint(newest)
    with pytest.warns(UserWarning, match="falling back"):
        path, payload = latest_valid(folder)
    assert payload["iteration"] == 1 and path == iteration_path(folder, 1)
    flipped = bytearray(iteration_path(folder, 1).read_bytes())
    flipped[-5] ^= 0xFF  # one flipped byte in the payload
    iteration_path(folder, 1).write_bytes(bytes(flipped))
    with pytest.raises(CheckpointError, match="sha256"):
        load_checkpoint(iteration_path(folder, 1))


def test_bad_budgets_and_beliefs():
    with pytest.raises(ValueError, match="Budget needs"):
        Budget()
    with pytest.raises(ValueError, match=">= 1"):
        Budget(simulations=0)
    with pytest.raises(ValueError, match="> 0"):
        Budget(seconds=-1.0)
    with pytest.raises(TypeError, match="bool"):
        Budget.of(True)
    with pytest.raises(ValueError, match="sum to 1"):
        CategoricalBelief([0.3, 0.3])
    with pytest.raises(ValueError, match="no hidden model"):
        CategoricalBelief([0.5, 0.5]).update(0, 0, 0)
    assert np.isclose(CategoricalBelief([0.25, 0.75]).probs.sum(), 1.0)
