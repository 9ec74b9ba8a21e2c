import numpy as np
import pytest

from hybridsa.models.mdp import CumulativeSampler, TabularMDP
from hybridsa.models.pomdp import TabularPOMDP
from hybridsa.types import ModelError


def two_state():
    T = np.zeros((2, 2, 2))
    T[0, 0, 0] = 1.0
    T[0, 1, 1] = 1.0
    T[1, :, 1] = 1.0
    R = np.array([[1.0, 0.0], [2.0, 2.0]])
    return T, R


def test_valid_mdp_builds_and_steps():
    T, R = two_state()
    mdp = TabularMDP(T, R, discount=0.9)
    import random

    assert mdp.step(0, None, 1, random.Random(0)) == (1, None, 0.0, False, 1)
    assert mdp.actions(0) == (0, 1)


def test_row_not_summing_to_one_names_state_action():
    T, R = two_state()
    T[1, 0, 1] = 0.7
    with pytest.raises(ModelError, match=r"s=1, a=0.*0\.7.*off by -0\.3"):
        TabularMDP(T, R)


def test_probability_outside_unit_interval_is_named():
    T, R = two_state()
    T[0, 1] = [1.5, -0.5]
    with pytest.raises(ModelError, match=r"T\[0, 1, 0\] = 1\.5.*not a probability"):
        TabularMDP(T, R)


def test_shape_and_discount_errors():
    T, R = two_state()
    with pytest.raises(ModelError, match="shape"):
        TabularMDP(T[:, :, :1], R)
    with pytest.raises(ModelError, match="R must have shape"):
        TabularMDP(T, R[:, :1])
    with pytest.raises(ModelError, match="discount"):
        TabularMDP(T, R, discount=1.5)
    with pytest.raises(ModelError, match="not finite"):
        TabularMDP(np.where(T == 1.0, np.nan, T), R)


def test_state_without_legal_action_is_refused():
    T, R = two_state()
    legal = np.ones((2, 2), dtype=bool)
    legal[0] = False
    with pytest.raises(ModelError, match="state 0 .* no legal action"):
        TabularMDP(T, R, legal=legal)


def test_sampler_frequencies_match_probabilities():
    P = np.array([[0.2, 0.0, 0.8], [0.5, 0.25, 0.25]])
    cs = CumulativeSampler(P)
    import random

    r = random.Random(3)
    for row in range(2):
        draws = np.bincount([cs.sample(row, r) for _ in range(40000)], minlength=3) / 40000
        np.testing.assert_allclose(draws, P[row], atol=0.01)
        batch = cs.sample_batch(np.full(40000, row), np.random.default_rng(4))
        np.testing.assert_allclose(np.bincount(batch, minlength=3) / 40000, P[row], atol=0.01)
    assert 1 not in {cs.sample(0, r) for _ in range(2000)}, "a zero-probability outcome was drawn"


def test_pomdp_validates_observation_rows():
    T = np.zeros((1, 2, 1, 1, 2))
    T[0, :, 0, 0, :] = np.eye(2)
    R = np.zeros((1, 2, 1))
    O = np.full((1, 1, 2, 2), 0.5)
    TabularPOMDP(T, R, O)
    O[0, 0, 1] = [0.6, 0.6]
    with pytest.raises(ModelError, match=r"O row \(a=0, s'=0, x'=1\) sums to 1\.2"):
        TabularPOMDP(T, R, O)
