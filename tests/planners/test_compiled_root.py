"""Root samples drawn inside the kernel (hybridsa/planners/search/compiled/root.py) against the exact belief they come from."""

from __future__ import annotations

import numpy as np
import pytest

from hybridsa.beliefs import BernsteinPoly, FactoredPoly, PolynomialBelief, WeightedParticles
from hybridsa.beliefs.mixture_table import MixtureTable
from hybridsa.planners.search.compiled.rng import new_state
from hybridsa.planners.search.compiled.root import draw_many

N_DRAWS = 40_000


def _box_belief() -> PolynomialBelief:
    """A factored box belief: a 2-D group of degree (3, 2) and a 1-D group of degree 4, non-negative coefficients."""
    rng = np.random.default_rng(3)
    density = FactoredPoly(
        [((0, 2), BernsteinPoly(rng.random((4, 3)), "box", 2)), ((1,), BernsteinPoly(rng.random(5), "box", 1))], 3
    )
    return PolynomialBelief("box", 3, density=density)


def _simplex_belief() -> PolynomialBelief:
    rng = np.random.default_rng(4)
    return PolynomialBelief("simplex", 3, density=BernsteinPoly(rng.random((5, 5)), "simplex", 3))


def _z_scores(draws: np.ndarray, belief) -> np.ndarray:
    """Standardised errors of the sample means and variances against the belief's exact moments."""
    n = len(draws)
    mean, var = belief.mean(), belief.var()
    z_mean = (draws.mean(0) - mean) / np.sqrt(var / n)
    centred = (draws - mean) ** 2
    z_var = (centred.mean(0) - var) / (centred.std(0) / np.sqrt(n))
    return np.abs(np.concatenate([z_mean, z_var]))


def _shifted(table: MixtureTable) -> MixtureTable:
    """A perturbed kernel input: every Beta / Dirichlet parameter one higher on the first axis (clipped)."""
    comp = table.comp.copy()
    comp[:, 0] = np.minimum(comp[:, 0] + 1, table.deg.max())
    return table._replace(comp=comp)


@pytest.mark.parametrize("make", [_box_belief, _simplex_belief], ids=["factored_box", "simplex"])
def test_kernel_draws_match_the_exact_moments_and_a_perturbed_kernel_does_not(make):
    belief = make()
    table = belief.lower_root()
    assert table is not None
    draws = draw_many(table, N_DRAWS, belief.dim, new_state(11))
    assert np.all(_z_scores(draws, belief) < 5.0)
    if belief.domain == "simplex":
        assert np.allclose(draws.sum(1), 1.0)
    bad = draw_many(_shifted(table), N_DRAWS, belief.dim, new_state(11))
    assert np.max(_z_scores(bad, belief)) > 5.0  # the control: the same check catches a shifted component


def test_the_same_stream_gives_the_same_draws():
    table = _box_belief().lower_root()
    a = draw_many(table, 100, 3, new_state(5))
    b = draw_many(table, 100, 3, new_state(5))
    c = draw_many(table, 100, 3, new_state(6))
    assert np.array_equal(a, b) and not np.array_equal(a, c)


def test_particle_draws_follow_the_weights():
    rng = np.random.default_rng(0)
    thetas = rng.random((6, 2))
    w = rng.random(6)
    belief = WeightedParticles(None, thetas)
    belief._set_logw(np.log(w / w.sum()))  # weights as after updates
    draws = draw_many(belief.lower_root(), N_DRAWS, 2, new_state(1))
    idx = np.array([np.flatnonzero((thetas == d).all(1))[0] for d in draws])
    freq = np.bincount(idx, minlength=6) / N_DRAWS
    p = w / w.sum()
    assert np.all(np.abs(freq - p) < 5 * np.sqrt(p * (1 - p) / N_DRAWS))


def test_signed_coefficients_do_not_lower():
    c = np.array([1.0, -0.2, 1.0])
    assert PolynomialBelief("box", 1, density=BernsteinPoly(c, "box", 1)).lower_root() is None


def test_a_belief_of_the_wrong_dimension_is_refused_naming_both():
    from hybridsa.domains.grid5 import make_grid5_problem
    from hybridsa.planners.search.compiled.planner import lowered_of
    from hybridsa.planners.search.compiled.root import lower_root

    problem = make_grid5_problem()
    lowered = lowered_of(problem.model)
    assert lower_root(problem.prior, lowered) is not None  # the right dimension lowers
    wrong = PolynomialBelief("box", lowered.theta_dim + 1)
    with pytest.raises(ValueError, match=rf"{lowered.theta_dim + 1} parameters.*θ of {lowered.theta_dim}"):
        lower_root(wrong, lowered)
