"""The joint HPP-MDP baseline (seed Ch.7 §6.1.2) on the compiled back end.

Statistical equivalence with the Python engine (the protocol of test_compiled_equivalence.py),
determinism, tree reuse on tuple states, and the automatic fallback of a joint model too large
to lower.
"""

from __future__ import annotations

import logging

import numpy as np
import pytest

from hybridsa.domains.navigation import make_navigation_problem
from hybridsa.domains.sequential_tasks import make_sequential_problem
from hybridsa.models import joint_lowering
from hybridsa.planners.make import mcts
from hybridsa.planners.search.compiled import CompiledMCTS, can_compile
from hybridsa.planners.search.mcts import MCTS, MCTSSettings
from tests.planners.test_compiled_equivalence import assert_equivalent


def test_sequential_tasks_equivalent():
    p = make_sequential_problem(2, 3)
    assert_equivalent(p.model, p.initial_state, p.prior, 200, {"max_depth": 3, "exploration": 0.5})


def test_navigation_two_theta_components_equivalent():
    p = make_navigation_problem("fixed", num_robots=2, segments=3)
    assert_equivalent(p.model, p.initial_state, p.prior, 150, {"max_depth": 8, "exploration": 5.0})


def test_checker_detects_another_robot():
    """Power: robot 2 succeeding at its high-reward task with 0.8 instead of 0.5 fails the check."""
    import hybridsa.domains.sequential_tasks as st

    p = make_sequential_problem(2, 3)
    high = st.TaskKind(st.HIGH.reward, 0.8, st.HIGH.human0, st.HIGH.human1)
    other = st.JointSAModel([p.model.robots[0], st.sequential_robot(st.task_list(1, 3, high=high))])
    with pytest.raises(AssertionError, match="engines disagree"):
        assert_equivalent(
            p.model, p.initial_state, p.prior, 200, {"max_depth": 3, "exploration": 0.5}, compiled_model=other
        )


def test_same_seed_same_result_and_engine_tag():
    p = make_sequential_problem(2, 10)
    st = MCTSSettings(max_depth=10, exploration=1.0, seed=7)
    r1 = CompiledMCTS(p.model, st).plan(p.initial_state, p.prior, 5000)
    r2 = CompiledMCTS(p.model, st).plan(p.initial_state, p.prior, 5000)
    np.testing.assert_array_equal(r1.q_values, r2.q_values)
    np.testing.assert_array_equal(r1.visits, r2.visits)
    assert r1.action == r2.action and r1.info["engine"] == "compiled" and r1.action in p.model.actions(p.initial_state)


def test_tree_reuse_on_joint_tuple_observations():
    p = make_sequential_problem(2, 10)
    m, s = p.model, p.initial_state
    planner = CompiledMCTS(m, MCTSSettings(max_depth=10, exploration=1.0, seed=3))
    res = planner.plan(s, p.prior, 3000)
    a = res.action
    s2 = m.step(s, [0.5], a, __import__("random").Random(0))[0]
    slot = list(m.actions(s)).index(a)
    child = planner.tree.child(0, slot, planner.lowered.state_id(s2))
    kept = int(planner.tree.node_visits[child])
    planner.advance(a, s2)
    assert kept > 0 and planner.num_nodes > 1 and int(planner.tree.node_visits[0]) == kept
    res2 = planner.plan(s2, p.prior.update(s, a, s2), 1000)
    assert res2.visits.sum() == kept + 1000
    planner.advance(a, ("not", "a state"))  # an observation that is not a joint state drops the tree
    assert planner.num_nodes == 0


def test_factory_falls_back_when_the_joint_model_is_too_large(monkeypatch, caplog):
    small = make_sequential_problem(2, 3)
    assert isinstance(mcts(small, 0, MCTSSettings()), CompiledMCTS)
    monkeypatch.setattr(joint_lowering, "MAX_BYTES", 1000)
    big = make_sequential_problem(2, 3)  # a new model object: the lowering cache does not know it
    with caplog.at_level(logging.WARNING):
        assert not can_compile(big.model)
    assert "too large to lower" in caplog.text
    planner = mcts(big, 0, MCTSSettings(max_depth=3))
    assert isinstance(planner, MCTS)
    assert planner.plan(big.initial_state, big.prior, 50).info["engine"] == "python"
    with pytest.raises(ValueError, match="does not lower"):
        mcts(big, 0, MCTSSettings(), backend="compiled")
