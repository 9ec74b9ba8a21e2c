"""The exact lookahead on the learned value (hybridsa/learn/lookahead.py).

* with the exact value V* in place of the net, a one-step lookahead's Q equals the exact solver's Q*,
  at the root and deeper, on a Bernstein-belief problem (sequential tasks) and a categorical one (Tiger);
* at depth = horizon it is the exact solver and never asks the net;
* a wrong value moves its Q by exactly the outcome-probability-weighted error (the net is read at the
  posterior of each outcome, with one step less to go);
* a generative model and a depth below 1 are refused by name; the factory refuses a net of another domain.
"""

from __future__ import annotations

import numpy as np
import pytest

from hybridsa.domains.sequential_tasks import make_sequential_problem
from hybridsa.domains.tiger import make_tiger_problem
from hybridsa.learn.checkpoint import CheckpointError
from hybridsa.learn.lookahead import NetLookahead, net_lookahead
from hybridsa.planners.solvers.exact import ExactSolver, NotExplicit

SEQ = make_sequential_problem(1, 6)
TIGER = make_tiger_problem(max_steps=5)


class ExactGuide:
    """A stand-in for the net: V* of the exact solver (plus ``shift(s, belief)``), counting its calls."""

    def __init__(self, solver: ExactSolver, shift=None):
        self.solver, self.shift, self.calls, self.meta, self.root_togo = solver, shift, 0, {}, 1

    def ensure(self):
        pass

    def togo(self, k):
        return k

    def outputs(self, s, belief, togo):
        self.calls += 1
        v = self.solver.node(s, belief, togo).value
        return v + (self.shift(s, belief) if self.shift else 0.0), None


def _walk(problem, steps, seed=0):
    """The (s, belief, steps to go) of a random path of ``steps`` decisions."""
    rng = np.random.default_rng(seed)
    m, s, b = problem.model, problem.initial_state, problem.prior
    out = [(s, b, problem.max_steps)]
    for t in range(steps):
        a = list(m.actions(s))[rng.integers(len(m.actions(s)))]
        outs = m.predictive(s, a, b)
        s2, o, _ = outs[rng.integers(len(outs))]
        b, s = b.update(s, a, s2, o), s2
        out.append((s, b, problem.max_steps - t - 1))
    return out


@pytest.mark.parametrize("problem", [SEQ, TIGER], ids=["seq_1x6", "tiger"])
def test_with_the_exact_value_one_step_gives_the_exact_q(problem):
    solver = ExactSolver(problem.model, problem.initial_state, problem.prior, problem.max_steps)
    look = NetLookahead(problem.model, ExactGuide(solver), depth=1)
    for s, b, k in _walk(problem, 3):
        res = look.plan(s, b, steps_left=k)
        q = solver.q_values(s, b, k)
        legal = list(problem.model.actions(s))
        np.testing.assert_allclose(res.q_values[legal], q[legal], rtol=0, atol=1e-9)
        assert res.action == int(legal[np.argmax(q[legal])]) or np.isclose(q[res.action], q[legal].max())
        assert res.simulations == res.info["leaf_evaluations"] >= (1 if k > 1 else 0)


def test_at_depth_horizon_it_is_the_exact_solver_and_never_asks_the_net():
    solver = ExactSolver(SEQ.model, SEQ.initial_state, SEQ.prior, SEQ.max_steps)
    guide = ExactGuide(solver, shift=lambda s, b: 1e6)  # would show in any Q that read it
    res = NetLookahead(SEQ.model, guide, depth=SEQ.max_steps).plan(
        SEQ.initial_state, SEQ.prior, steps_left=SEQ.max_steps
    )
    legal = list(SEQ.model.actions(SEQ.initial_state))
    np.testing.assert_allclose(
        res.q_values[legal], solver.q_values(SEQ.initial_state, SEQ.prior, SEQ.max_steps)[legal], atol=1e-9
    )
    assert guide.calls == 0 and res.simulations == 0


def test_a_wrong_value_moves_q_by_the_outcome_weighted_error():
    """Shift the value by the posterior variance of θ: each Q moves by E[Var(θ | outcome)], which for the human's
    action is below the root's Var(θ), so the net is read at each outcome's own posterior, not at the root's."""
    solver = ExactSolver(SEQ.model, SEQ.initial_state, SEQ.prior, SEQ.max_steps)
    s, b, k = SEQ.initial_state, SEQ.prior, SEQ.max_steps
    exact = NetLookahead(SEQ.model, ExactGuide(solver)).plan(s, b, steps_left=k).q_values
    shifted = (
        NetLookahead(SEQ.model, ExactGuide(solver, shift=lambda s2, b2: float(b2.var()[0])))
        .plan(s, b, steps_left=k)
        .q_values
    )
    gaps = []
    for a in SEQ.model.actions(s):
        moved = sum(p * float(b.update(s, a, s2, o).var()[0]) for s2, o, p in SEQ.model.predictive(s, a, b))
        assert abs((shifted[a] - exact[a]) - moved) < 1e-9
        gaps.append(float(b.var()[0]) - moved)
    assert max(gaps) > 1e-3  # the human's outcome is informative: reading the root's belief would fail above


def test_bad_input_is_refused_by_name():
    class Generative:
        def actions(self, s):
            return (0,)

    with pytest.raises(NotExplicit, match="predictive"):
        NetLookahead(Generative(), ExactGuide(None))
    with pytest.raises(ValueError, match="depth must be >= 1"):
        NetLookahead(SEQ.model, ExactGuide(None), depth=0)
    planner = net_lookahead(SEQ, 0, None, checkpoint=None)
    with pytest.raises(CheckpointError, match="checkpoint"):
        planner.plan(SEQ.initial_state, SEQ.prior, steps_left=SEQ.max_steps)
