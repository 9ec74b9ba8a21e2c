"""Numerical robustness: long runs, deprivation, impossible observations, extreme parameters."""

import math

import numpy as np
import pytest

from hybridsa.beliefs import ParticleFilter, WeightedParticles
from hybridsa.beliefs.bernstein import BernsteinPoly
from hybridsa.beliefs.categorical import CategoricalBelief
from hybridsa.beliefs.polynomial import PolynomialBelief
from hybridsa.domains.tiger import LISTEN, make_tiger
from hybridsa.models.mdp import TabularMDP
from hybridsa.planners.search.mcts import MCTS
from hybridsa.planners.solvers.value_iteration import value_iteration
from hybridsa.runs.episodes import run_episode
from hybridsa.types import ImpossibleObservation, Problem


def test_polynomial_belief_over_ten_thousand_updates():
    """10^4 Bernoulli updates with 0.2 + 0.6θ, exact (no degree cap: the degree reaches 10^4)."""
    rng = np.random.default_rng(0)
    theta = 0.7
    win, lose = BernsteinPoly.linear(0.2, [0.6], "box"), BernsteinPoly.linear(0.8, [-0.6], "box")
    b = PolynomialBelief("box", 1)
    ev = 0.0
    for _ in range(10_000):
        success = rng.random() < 0.2 + 0.6 * theta
        b = b.condition(win if success else lose)
        assert math.isfinite(b.log_evidence) and b.log_evidence < ev
        ev = b.log_evidence
    m, v = float(b.mean()[0]), float(b.var()[0])
    assert np.all(np.isfinite(b.density.coeffs))
    assert abs(m - theta) < 0.05 and 0 < v < 1e-3


def test_particle_deprivation_raises_or_reinvigorates():
    lik = lambda s, a, s2, o, th: (th[:, 0] > 0.99).astype(float)
    prior = lambda rng, m: rng.random((m, 1))
    wp = WeightedParticles(lik, prior_sampler=prior, num_particles=50, seed=1)
    with pytest.raises(ImpossibleObservation):
        wp.update(0, 0, 1)
    pf = ParticleFilter(lik, prior_sampler=prior, num_particles=50, seed=1, on_deprivation="reinvigorate")
    post = pf.update(0, 0, 1)
    assert post.reinvigorations == 1 and np.isclose(post.weights.sum(), 1.0)


class _Liar:
    """A world that, after listening, reports "door-opened": probability 0 in the Tiger model."""

    def __init__(self, model):
        self.model, self.discount, self.num_actions = model, model.discount, model.num_actions

    def actions(self, s):
        return self.model.actions(s)

    def step(self, s, x, a, rng):
        return 0, x, -1.0, False, 2


def test_impossible_observation_on_the_real_system():
    model = make_tiger("episodic")
    prior = CategoricalBelief.uniform(2, model)
    # Direct: the exact belief refuses, naming the action and the observation.
    with pytest.raises(ImpossibleObservation, match=r"observation \(0, 2\) after action 0"):
        prior.update(0, LISTEN, 0, 2)
    # In an episode whose world is not the planner's model: the episode goes on with the last
    # belief and says so (belief_lost); planning does not crash.
    problem = Problem("liar", model, prior, 0, lambda rng: 0, max_steps=3, env=_Liar(model), timeout_is_failure=False)
    res = run_episode(problem, MCTS(model, max_depth=3, exploration=20), 30, seed=0)
    assert res.belief_lost and res.steps == 3


def test_extreme_probabilities_and_ssp_with_absorbing_goal():
    # Deterministic chain with probability-1 rows, gamma = 1, goal absorbing.
    T = np.zeros((3, 1, 3))
    T[0, 0, 1] = T[1, 0, 2] = T[2, 0, 2] = 1.0
    mdp = TabularMDP(T, [[-1.0], [-1.0], [0.0]], discount=1.0, terminal=[2])
    np.testing.assert_allclose(value_iteration(mdp).V, [-2, -1, 0])
    res = MCTS(mdp, max_depth=10).plan(0, CategoricalBelief([1.0]), 50)
    assert res.q_values[0] == -2.0
    # Certain belief: sampling always gives the certain state, updates stay certain.
    b = CategoricalBelief.point(2, 1, make_tiger())
    assert set(b.sample(np.random.default_rng(0), 100)) == {1}
    assert b.update(0, LISTEN, 0, 0).probs[1] == 1.0


def test_degenerate_simplex_corner():
    """A simplex belief pushed to a corner (θ1 -> 1) stays normalised and samples stay in the simplex."""
    b = PolynomialBelief("simplex", 3)
    corner = BernsteinPoly.linear(0.0, [1.0, 0.0, 0.0], "simplex")  # likelihood θ1
    for _ in range(200):
        b = b.condition(corner)
    xs = b.sample(np.random.default_rng(0), 2000)
    assert np.all(xs >= -1e-12) and np.allclose(xs.sum(axis=1), 1.0)
    assert b.mean()[0] > 0.98
