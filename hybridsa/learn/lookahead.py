"""Exact lookahead on the learned value: expectimax over the model to depth d, the net's value below.

For a decision at observable state ``s`` with belief ``b`` and ``k`` decisions left::

    Q_d(s, b, a) = E_b[r | s, a] + γ Σ_{s2, o} P_b(s2, o | s, a) V_{d-1}(s2, b', k - 1),   b' = b.update(s, a, s2, o)
    V_0(s, b, k) = V_net(s, b, k)        (0 when k = 0 or s is terminal)
    V_d(s, b, k) = max_a Q_d(s, b, a)

with the outcome distribution and the posterior taken from the model and the belief themselves,
exactly (the explicit-model contract of hybridsa/planners/solvers/exact.py: ``predictive``,
``expected_reward``).  At depth = horizon it *is* the exact solver and never asks the net.

Why this and not more simulations: in guided PUCT search at 100 simulations each root action of
seq_3x10 (8 joint actions) gets ~12 of them, and its Q is a sample mean of outcome rewards of
±1: a standard error near 0.3, larger than the value differences the net gets right.  Here the
expectation over outcomes is exact and every outcome's posterior is the one the agent would hold,
so the only error left is the net's (docs/learned/hundredth_beliefs.md measures it).

Cost: one net evaluation per depth-d outcome path (seq_3x10, depth 1: at most 64), fewer where
equal posteriors of a belief with a canonical ``key()`` share one.  ``PlanResult.simulations``
reports the count (each is what ends one simulation of a search), ``info["leaf_evaluations"]`` too.
Models: any explicit one (Tiger, the SO-SAS, HP²-MDPs, the joint multi-robot model) and the
cont-MOMDP, whose predictive is its row at the particle mean.
"""

from __future__ import annotations

import time

import numpy as np

from hybridsa.learn.guide import Guide
from hybridsa.planners.make import budgetless
from hybridsa.planners.solvers.exact import check_explicit
from hybridsa.types import PlanResult


class NetLookahead:
    """Depth-``depth`` expectimax with the net's value at the leaves (module docstring); the Planner contract.

    Args:
        model: an explicit model (``predictive``, ``expected_reward``, ``is_terminal``, ``actions``,
            ``num_actions``, ``discount``).
        guide: a :class:`~hybridsa.learn.guided.Guide` (loads lazily; ``outputs(s, belief, togo)[0]`` is read).
        depth: decisions expanded exactly (>= 1).
        horizon: decisions per episode, for the steps to go when the runner does not pass
            ``steps_left`` (a continuing problem: the net is asked with ``guide.togo``).

    Raises:
        NotExplicit: a generative model (no ``predictive`` / ``expected_reward``), naming what is missing.
        ValueError: ``depth < 1``.
    """

    def __init__(self, model, guide: Guide, depth: int = 1, horizon: int | None = None):
        check_explicit(model)
        if depth < 1:
            raise ValueError(f"lookahead depth must be >= 1, got {depth}")
        self.model, self.guide, self.depth, self.horizon = model, guide, int(depth), horizon
        self.discount = float(getattr(model, "discount", 1.0))
        self._t = 0
        self._leaves: dict = {}

    def reset(self) -> None:
        self._t = 0

    def advance(self, a, o) -> None:
        pass

    def plan(self, s, belief, budget=None, steps_left: int | None = None) -> PlanResult:
        """Q_depth of every legal action at ``(s, belief)``; the argmax (first on ties) is the action.

        Returns:
            PlanResult with ``q_values`` (num_actions,) (NaN where illegal), ``simulations`` the net
            evaluations made (distinct leaves), ``info["leaf_evaluations"]`` the same.
        """
        t0 = time.perf_counter()
        self.guide.ensure()
        k = self._steps_to_go(steps_left)
        # k counts the episode's decisions already (not a search depth): no offset (Guide.start_search); a continuing
        # problem's net is asked with k at every leaf (Guide.togo).
        self.guide.root_togo, self.guide.togo_offset = k, 0
        self._t += 1
        self._leaves, self._evals = {}, 0
        A = self.model.num_actions
        q = np.full(A, np.nan)
        for a in self.model.actions(s):
            q[a] = self._q(s, belief, a, k, self.depth)
        action = int(np.nanargmax(q))
        n = self._evals
        return PlanResult(
            action,
            q,
            np.zeros(A, dtype=np.int64),
            n,
            time.perf_counter() - t0,
            float(q[action]),
            {"engine": "lookahead", "leaf_evaluations": n},
        )

    def _steps_to_go(self, steps_left: int | None) -> int:
        return int(steps_left) if steps_left is not None else self.guide.episode_togo(self._t, self.horizon)

    def _q(self, s, belief, a, k: int, d: int) -> float:
        m = self.model
        q = m.expected_reward(s, a, belief)
        if k <= 1:
            return q
        future = 0.0
        for s2, o, p in m.predictive(s, a, belief):
            if m.is_terminal(s2):
                continue
            future += p * self._value(s2, belief.update(s, a, s2, o), k - 1, d - 1)
        return q + self.discount * future

    def _value(self, s, belief, k: int, d: int) -> float:
        if d == 0:
            # Equal posteriors reached by different outcomes share one evaluation, for beliefs with a canonical
            # key; a keyless belief (particles) is evaluated each time (an id could be reused once it is freed).
            key = (s, k, belief.key()) if getattr(belief, "key", None) is not None else None
            v = self._leaves.get(key) if key is not None else None
            if v is None:
                self._evals += 1
                v = float(self.guide.outputs(s, belief, self.guide.togo(k))[0])
                if key is not None:
                    self._leaves[key] = v
            return v
        return max(self._q(s, belief, a, k, d) for a in self.model.actions(s))


@budgetless
def net_lookahead(problem, seed: int, settings, checkpoint: str, depth: int = 1):
    """Planner factory (conf/planner/net_lookahead.yaml): :class:`NetLookahead` with ``checkpoint``'s net.

    The net is checked against ``problem`` at the first decision like guided search's (domain,
    horizon, parameters, feature width): another one is refused by name.  ``seed`` and
    ``settings`` are unused (the lookahead is deterministic and has no search settings).
    """
    return NetLookahead(
        problem.model,
        Guide.lazy(checkpoint, problem),
        depth=depth,
        horizon=problem.max_steps if problem.finite_horizon else None,
    )
