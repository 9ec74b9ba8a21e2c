"""Clairvoyant and θ-blind references for a drifting θ (hybridsa/planners/baselines/drift_references.py).

* the clairvoyant root belief is a point at the θ the world last reported; without one it refuses;
* the θ-blind root belief follows the model's average drift of the actions taken (human actions tire it,
  autonomy leaves it) and never what the outcomes say: two episodes with other photo outcomes but the
  same actions give it the same belief;
* in an episode the clairvoyant reference is told the truth by run_episode and plans from it;
* bad input (a mode, a model without drift) is refused by name.
"""

from __future__ import annotations

import numpy as np
import pytest

from hybridsa.domains.uav_continuous import make_uav_continuous_problem
from hybridsa.planners.baselines.drift_references import DriftReferencePlanner, drift_reference
from hybridsa.planners.search.mcts import MCTSSettings
from hybridsa.runs.episodes import run_episode

P = make_uav_continuous_problem(n_t=5)
SET = MCTSSettings(max_depth=10, exploration=300.0)
HUMAN, AUTO = P.model.info["human"], P.model.info["auto"]


def _planner(mode, seed=0):
    return drift_reference(P, seed, SET, mode=mode, num_particles=400, backend="compiled")


def test_clairvoyant_plans_from_the_reported_truth_and_needs_it():
    pl = _planner("clairvoyant")
    with pytest.raises(ValueError, match="needs the true θ"):
        pl.plan(P.initial_state, P.prior, 20)
    pl.observe_truth([0.3, 0.7])
    b = pl._root_belief()
    np.testing.assert_allclose(b.particles, np.tile([0.3, 0.7], (400, 1)))


def test_blind_belief_follows_the_average_drift_of_the_actions_not_the_outcomes():
    pl = _planner("blind")
    s = P.initial_state
    for a in (HUMAN, HUMAN, AUTO, HUMAN):
        pl._last = (s, a)
        pl.advance(a, s)  # the observation is ignored by the blind belief
    tired = pl._blind[:, 1]
    # three human actions at drift N(1/5, 0.1²), clipped to [0, 1]: mean ≈ 0.6, sd ≈ 0.1·√3
    assert abs(tired.mean() - 0.6) < 0.03 and 0.12 < tired.std() < 0.22
    other = _planner("blind")
    for a in (HUMAN, HUMAN, AUTO, HUMAN):
        other._last = (s, a)
        other.advance(a, 99)
    np.testing.assert_array_equal(pl._blind, other._blind)  # same seed, same actions: the same belief


def test_episode_runs_and_the_clairvoyant_is_told_the_truth():
    pl = _planner("clairvoyant", seed=3)
    res = run_episode(P, pl, 200, seed=5)
    assert res.steps >= 4 and res.engine == "compiled" and pl._truth is not None
    assert 0.0 <= pl._truth[1] <= 1.0 and abs(pl._truth.sum() - 1.0) < 1e-9


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="mode must be one of"):
        DriftReferencePlanner(None, P.model, "oracle")
    with pytest.raises(ValueError, match="num_particles must be >= 1"):
        DriftReferencePlanner(None, P.model, "blind", num_particles=0)
    from hybridsa.domains.tiger import make_tiger_problem

    with pytest.raises(ValueError, match="drifting θ"):
        drift_reference(make_tiger_problem(), 0, SET, mode="blind")
