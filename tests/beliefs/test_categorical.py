import math

import numpy as np
import pytest

from hybridsa.beliefs.categorical import CategoricalBelief
from hybridsa.domains.tiger import HEAR_LEFT, LISTEN, OPEN_LEFT, OPENED, make_tiger
from tests.contracts import assert_raises_impossible, check_belief


def test_contract():
    tiger = make_tiger("reset")
    check_belief(CategoricalBelief.uniform(2, tiger), (0, LISTEN, 0, HEAR_LEFT))


def test_tiger_bayes_update_by_hand():
    tiger = make_tiger("reset")
    b = CategoricalBelief.uniform(2, tiger).update(0, LISTEN, 0, HEAR_LEFT)
    np.testing.assert_allclose(b.probs, [0.85, 0.15])
    assert b.log_evidence == pytest.approx(math.log(0.5))
    b2 = b.update(0, LISTEN, 0, HEAR_LEFT)
    np.testing.assert_allclose(b2.probs[0], 0.85**2 / (0.85**2 + 0.15**2))
    assert b2.log_evidence == pytest.approx(math.log(0.5) + math.log(0.85 * 0.85 + 0.15 * 0.15))
    # Opening resets the tiger: the belief returns to uniform whatever was heard.
    np.testing.assert_allclose(b2.update(0, OPEN_LEFT, 0, HEAR_LEFT).probs, [0.5, 0.5])


def test_impossible_observation_raises_with_context():
    tiger = make_tiger("episodic")
    b = CategoricalBelief.uniform(2, tiger)
    err = assert_raises_impossible(b, (0, LISTEN, 0, OPENED))
    assert err.belief is b and "zero probability" in str(err)


def test_invalid_probabilities_rejected():
    with pytest.raises(ValueError, match="sum to 1"):
        CategoricalBelief([0.5, 0.6])
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        CategoricalBelief([1.5, -0.5])


def test_sampling_frequencies():
    b = CategoricalBelief([0.2, 0.5, 0.3])
    xs = np.array(b.sample(np.random.default_rng(0), 30000))
    np.testing.assert_allclose(np.bincount(xs, minlength=3) / 30000, [0.2, 0.5, 0.3], atol=0.01)
