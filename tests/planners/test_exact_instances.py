"""Oracle >= exact Bayes value >= any fixed policy, on every exact-solvable instance of the regret study."""

import numpy as np
import pytest
from hydra import compose, initialize_config_dir
from hydra.utils import instantiate

from hybridsa.experiments.config import register_configs
from hybridsa.planners.solvers.exact import ExactSolver
from hybridsa.planners.solvers.value_iteration import finite_horizon
from tests.experiments.test_eval_pipeline import CONF

register_configs()


def problem_of(domain):
    with initialize_config_dir(version_base="1.3", config_dir=CONF):
        return instantiate(compose("eval", overrides=[f"domain={domain}"]).domain.factory)


class KnownTheta:
    """A point-mass belief at θ: the exact solver then solves the MDP of a known human."""

    def __init__(self, theta):
        self.theta = np.asarray(theta, dtype=float)

    def expected(self, poly):
        return float(poly(self.theta))

    def update(self, s, a, s2, o=None):
        return self

    def key(self):
        return ("known", tuple(self.theta.tolist()))


def fixed_policies(model, s0):
    """Always take the k-th legal action, for every k that exists in the start state."""
    return [
        lambda s, b, k, j=j: model.actions(s)[min(j, len(model.actions(s)) - 1)] for j in range(len(model.actions(s0)))
    ]


@pytest.mark.parametrize("domain", ["seq_1x6", "seq_2x3"])
def test_polynomial_instances(domain):
    p = problem_of(domain)
    H = p.max_steps
    exact = ExactSolver(p.model, p.initial_state, p.prior, H)
    # Oracle: E_θ[V*_θ] under the uniform prior, by Gauss-Legendre quadrature on [0, 1].
    x, w = np.polynomial.legendre.leggauss(24)
    oracle = sum(
        0.5 * wi * ExactSolver(p.model, p.initial_state, KnownTheta([0.5 * (xi + 1)]), H).value for xi, wi in zip(x, w)
    )
    assert oracle >= exact.value - 1e-9
    for pol in fixed_policies(p.model, p.initial_state):
        fixed = ExactSolver(p.model, p.initial_state, p.prior, H, policy=pol).value
        assert exact.value >= fixed - 1e-9
    assert oracle > exact.value + 1e-4, "knowing the human's θ must be worth something"


def test_truncated_uav():
    p = problem_of("uav_h12")
    H = p.max_steps
    exact = ExactSolver(p.model, p.initial_state, p.prior, H)
    mdp = p.model.known_hidden_mdp()
    X = p.model.num_hidden
    V = finite_horizon(mdp, H).V[H]
    oracle = float(sum(p.prior.probs[x] * V[p.initial_state * X + x] for x in range(X)))
    assert oracle >= exact.value - 1e-9
    for pol in fixed_policies(p.model, p.initial_state):
        assert exact.value >= ExactSolver(p.model, p.initial_state, p.prior, H, policy=pol).value - 1e-9
