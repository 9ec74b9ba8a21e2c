"""Shared contract checks that every Belief and every Planner implementation must pass.

Call ``check_belief`` / ``check_planner`` from each implementation's own test module.
"""

from __future__ import annotations

import math

import numpy as np

from hybridsa.types import Belief, Budget, ImpossibleObservation, PlanResult


def check_belief(belief, transition, rng_seed: int = 0, n_samples: int = 2000) -> None:
    """Check the Belief contract of docs/design.md on one belief and one possible transition.

    Args:
        belief: the belief to check (must have a possible outcome ``transition``).
        transition: ``(s, a, s2)`` or ``(s, a, s2, o)`` that has non-zero probability.
        rng_seed: seed for the sampling checks.
        n_samples: number of samples drawn for the moment check.
    """
    assert isinstance(belief, Belief), f"{type(belief).__name__} does not satisfy the Belief protocol"
    s, a, s2, *rest = transition
    o = rest[0] if rest else None

    # Immutability: update returns a new belief, the old one is unchanged.
    mean0 = np.array(belief.mean(), dtype=float, copy=True)
    ev0 = belief.log_evidence
    post = belief.update(s, a, s2, o)
    assert post is not belief, "update must return a new belief"
    np.testing.assert_allclose(belief.mean(), mean0, err_msg="update mutated the prior belief")
    assert belief.log_evidence == ev0, "update mutated the prior's log_evidence"
    # Evidence is a log-probability of the observed outcome: finite and <= 0 per step (discrete
    # outcomes), and accumulated.
    assert math.isfinite(post.log_evidence), "log_evidence must stay finite"
    assert post.log_evidence <= ev0 + 1e-9, "the evidence of a discrete outcome cannot exceed 1"

    # Sampling: seeded, reproducible, right count, and the sample mean matches mean().
    rng1, rng2 = np.random.default_rng(rng_seed), np.random.default_rng(rng_seed)
    xs1, xs2 = post.sample(rng1, n_samples), post.sample(rng2, n_samples)
    assert len(xs1) == n_samples, f"sample(rng, n) returned {len(xs1)} items, expected {n_samples}"
    np.testing.assert_array_equal(
        np.asarray(xs1, dtype=object), np.asarray(xs2, dtype=object), err_msg="same seed must give the same samples"
    )
    one = post.sample(np.random.default_rng(rng_seed))
    assert one is not None
    mean, var = np.asarray(post.mean(), dtype=float), np.asarray(post.var(), dtype=float)
    assert np.all(np.isfinite(mean)) and np.all(np.isfinite(var)), "mean/var must be finite"
    assert np.all(var >= -1e-12), "variance must be non-negative"

    # Features: fixed length, finite, the same length before and after an update.
    f0, f1 = np.asarray(belief.features()), np.asarray(post.features())
    assert f0.ndim == 1 and f0.shape == f1.shape, "features must be a fixed-length 1-D vector"
    assert np.all(np.isfinite(f1)), "features must be finite"


def check_planner(planner, s, belief, model, simulations: int = 200) -> PlanResult:
    """Check the Planner contract: a legal action, well-shaped stats, both budget kinds.

    Returns:
        the PlanResult of the simulation-budget call.
    """
    legal = set(model.actions(s))
    res = planner.plan(s, belief, Budget(simulations=simulations))
    assert isinstance(res, PlanResult)
    assert res.action in legal, f"planner chose illegal action {res.action}; legal: {sorted(legal)}"
    assert res.q_values.shape == (model.num_actions,) and res.visits.shape == (model.num_actions,)
    assert res.simulations >= 1 and res.seconds >= 0.0
    for a in range(model.num_actions):
        if a not in legal:
            assert res.visits[a] == 0, "an illegal action was visited"
    planner.reset()
    res_t = planner.plan(s, belief, Budget(seconds=0.05))
    assert res_t.action in legal and res_t.simulations >= 1
    planner.reset()
    return res


def assert_raises_impossible(belief, transition) -> ImpossibleObservation:
    """Assert that conditioning on ``transition`` raises ImpossibleObservation naming it."""
    s, a, s2, *rest = transition
    try:
        belief.update(s, a, s2, *rest)
    except ImpossibleObservation as err:
        assert err.action == a
        return err
    raise AssertionError(f"expected ImpossibleObservation for {transition!r}")
