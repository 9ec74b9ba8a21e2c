"""BA-MOMDP (seed Ch.6 Def. 7, eq. 11, Algorithm 1) on the UAV: levels, the belief update by hand, BAMCP."""

import math
import random

import numpy as np
import pytest

from hybridsa.beliefs.dirichlet import BAMOMDPSample
from hybridsa.domains.uav import AUTO, HUMAN
from hybridsa.domains.uav_continuous import make_uav_continuous
from hybridsa.models.ba_momdp import BAMOMDP, SEED_LEVELS
from hybridsa.planners.search.mcts import MCTS, MCTSSettings
from hybridsa.types import ModelError
from tests.contracts import check_belief, check_planner

CONT = make_uav_continuous(5.0)
S0 = CONT.initial_state  # W1, no photo
GOOD = CONT.space.encode(("W1", 1, 0, 0, 0))  # the first photo was good


def levels(tired):
    t = np.asarray(tired, dtype=float)
    return np.column_stack([1 - t, t])


def test_level_transitions_mix_the_behaviours():
    ba = BAMOMDP(CONT, levels(SEED_LEVELS))
    # P(good | θ̃) = 0.9 (1 - t) + 0.3 t at t = 0, 1/3, 2/3, 1
    np.testing.assert_allclose(ba.obs_likelihood(S0, HUMAN, GOOD, np.arange(4)), [0.9, 0.7, 0.5, 0.3])
    np.testing.assert_allclose(ba.obs_likelihood(S0, AUTO, GOOD, np.arange(4)), [0.6] * 4)
    np.testing.assert_allclose(ba.b0, [1, 0, 0, 0])  # the known alert start
    assert ba.hidden_key(HUMAN) == 0 and ba.hidden_key(AUTO) is None
    with pytest.raises(ModelError, match="levels"):
        BAMOMDP(CONT, [[0.5, 0.6]])


def test_algorithm1_two_bad_photos_by_hand():
    """Levels tired ∈ {0, 1}, b0 = (1, 0), uniform Dirichlet; two bad human photos (lik 0.1 / 0.7).

    Step 1: only θ̃ = 0; evidence 0.1; it moves to 0 or 1 w.p. 1/2 each (counts δ00 / δ01).
    Step 2: weights 0.5·0.1, 0.5·0.7 -> 0.125, 0.875 (evidence 0.4); from θ̃ = 0 with counts
    (1, 0) the predictive is (2/3, 1/3); from θ̃ = 1 (no counts yet) it is (1/2, 1/2):
    hypotheses 0.125·2/3, 0.125/3, 0.4375, 0.4375.
    """
    ba = BAMOMDP(CONT, levels([0.0, 1.0]), top_k=None)
    b1 = ba.belief().update(S0, HUMAN, S0)
    assert b1.log_evidence == pytest.approx(math.log(0.1))
    np.testing.assert_allclose(b1.marginal(), [0.5, 0.5])
    b2 = b1.update(S0, HUMAN, S0)
    assert b2.log_evidence == pytest.approx(math.log(0.1) + math.log(0.4))
    got = sorted(w for _, _, w in b2.hypotheses)
    assert got == pytest.approx(sorted([0.125 * 2 / 3, 0.125 / 3, 0.4375, 0.4375]))
    np.testing.assert_allclose(b2.marginal(), [0.125 * 2 / 3 + 0.4375, 0.125 / 3 + 0.4375])
    # the hypothesis "stayed alert twice" has counts φ[0, 0, 0] = 2
    stay = [(c, w) for i, c, w in b2.hypotheses if i == 0 and c[0, 0, 0] == 2]
    assert len(stay) == 1 and stay[0][1] == pytest.approx(0.125 * 2 / 3)
    # top-K monitoring keeps the two 0.4375 hypotheses and renormalises
    k2 = BAMOMDP(CONT, levels([0.0, 1.0]), top_k=2).belief().update(S0, HUMAN, S0).update(S0, HUMAN, S0)
    np.testing.assert_allclose(k2.marginal(), [0.5, 0.5])
    assert k2.dropped_mass == pytest.approx(0.125)
    # an autonomy step learns nothing about λ: counts unchanged, weights reweighed by 0.6 for all
    a = b2.update(S0, AUTO, GOOD)
    np.testing.assert_allclose(a.marginal(), b2.marginal())
    assert a.log_evidence == pytest.approx(b2.log_evidence + math.log(0.6))


def test_step_uses_the_level_then_advances_it():
    ba = BAMOMDP(CONT, levels(SEED_LEVELS))
    to_tired = np.zeros((1, 4, 4))
    to_tired[0, :, 3] = 1.0  # every human action makes the human fully tired
    x = BAMOMDPSample(1, None, to_tired, ba.hidden_key)
    rng, n, good = random.Random(0), 20000, 0
    for _ in range(n):
        s2, x2, r, done, o = ba.step(S0, x, HUMAN, rng)
        good += s2 == GOOD
        assert x2.theta_index == 3 and r == -60.0 and not done and o == s2
    assert good / n == pytest.approx(0.7, abs=4 * math.sqrt(0.21 / n))  # the level before the move
    s2, x2, *_ = ba.step(S0, x, AUTO, rng)
    assert x2 is x


def test_belief_and_bamcp_contracts():
    ba = BAMOMDP(CONT, levels(SEED_LEVELS), top_k=50)
    b = ba.belief()
    check_belief(b, (S0, HUMAN, GOOD))
    check_belief(b.update(S0, HUMAN, S0), (S0, AUTO, GOOD))
    check_planner(MCTS(ba, MCTSSettings(max_depth=20, exploration=300.0, seed=0)), S0, b, ba)
