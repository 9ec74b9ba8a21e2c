"""Shared contracts: Model, Belief, Planner and the small values they exchange.

Every model in the thesis splits its state into an observable part ``s`` and a hidden part
``x`` (a profile state, static parameters theta, a drifting theta, ...).  Everything here is
deliberately small so that any chapter's model, belief or planner can be written against it.

Conventions
-----------
* Actions are integers ``0 .. model.num_actions - 1``; ``model.actions(s)`` lists the legal ones.
* ``model.step`` draws scalars from a :class:`random.Random` (``FastRNG``).  docs/design.md asks for an
  ``np.random.Generator`` everywhere, but a scalar ``Generator.random()`` costs ~290 ns here
  against ~23 ns for ``random.Random.random()`` (measured on this machine), and the search calls
  ``step`` millions of times.  Vectorised code (belief sampling, batched rollouts) keeps using
  ``np.random.Generator``.  Both are derived from one seed by :func:`make_rngs`, so a seed still
  fixes every result.
* Rewards are rewards: a stochastic-shortest-path cost is a negative reward.
"""

from __future__ import annotations

import operator
import random
from collections.abc import Hashable, Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple, Protocol, runtime_checkable

import numpy as np

FastRNG = random.Random


def make_rngs(seed: int | np.random.Generator) -> tuple[np.random.Generator, FastRNG]:
    """Derive the vectorised and the scalar random streams from one seed.

    Args:
        seed: an integer seed or a Generator (which is consumed to seed the scalar stream).

    Returns:
        ``(np_rng, fast_rng)``: a ``np.random.Generator`` and a seeded ``random.Random``.
    """
    np_rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
    return np_rng, FastRNG(int(np_rng.integers(0, 2**63 - 1)))


class ModelError(ValueError):
    """An ill-formed model: the message names the offending state/action and by how much."""


class ImpossibleObservation(RuntimeError):
    """A belief was asked to condition on an outcome it gives probability zero.

    Attributes:
        belief: the belief before the update.
        state: the observable state ``s`` before the action.
        action: the action taken.
        observation: the outcome that was judged impossible (``s'`` or ``(s', o)``).
    """

    def __init__(self, belief: Any, state: Any, action: Any, observation: Any, detail: str = ""):
        self.belief, self.state, self.action, self.observation = belief, state, action, observation
        msg = (
            f"observation {observation!r} after action {action!r} in state {state!r} has zero "
            f"probability under the current belief ({type(belief).__name__})"
        )
        super().__init__(msg + (f": {detail}" if detail else ""))


class StepResult(NamedTuple):
    """One generative step.  Models may return a plain 5-tuple in this order (it is faster).

    Attributes:
        next_state: the observable next state ``s'``.
        next_hidden: the hidden next state ``x'``.
        reward: the immediate reward (a cost is negative).
        done: whether ``s'`` is terminal (no reward follows).
        observation: what the agent perceives; it must determine ``s'`` (default: ``s'`` itself).
    """

    next_state: Hashable
    next_hidden: Any
    reward: float
    done: bool
    observation: Hashable


@runtime_checkable
class Model(Protocol):
    """A generative decision process with observable state ``s`` and hidden part ``x``."""

    num_actions: int
    discount: float

    def actions(self, s: Hashable) -> Sequence[int]:
        """Legal actions in observable state ``s`` (a non-empty sequence of ints)."""

    def step(self, s: Hashable, x: Any, a: int, rng: FastRNG) -> StepResult:
        """Sample ``(s', x', r, done, o)`` from the model."""


@runtime_checkable
class Belief(Protocol):
    """An immutable distribution over the hidden part ``x``; the engines' root sampler.

    Root sampling (the Python engine) calls ``sample(rng, n)``.  The compiled engine first asks for
    ``lower_root()``: the belief as a mixture table (hybridsa/beliefs/mixture_table.py) from which the kernel draws
    each simulation's hidden index or θ itself (the categorical, particle and polynomial beliefs; None when it has
    none).  Otherwise it takes ``sample_arrays(rng, n)`` where the model is lowered with an ``array_encoder`` (the
    BA-MOMDP belief: the same draws as ``sample``, as kernel arrays) or ``sample`` (hybridsa/models/lowered.py
    ``sample_root``).
    The leaf evaluator and prior plug-ins are in hybridsa/planners/search/plugins.py.
    """

    log_evidence: float

    def update(self, s: Hashable, a: int, s2: Hashable, o: Hashable | None = None) -> Belief:
        """Condition on the observed transition; raises ImpossibleObservation if it has prob. 0."""

    def sample(self, rng: np.random.Generator, n: int | None = None) -> Any:
        """One hidden state (``n is None``) or a sequence of ``n`` of them."""

    def mean(self) -> np.ndarray: ...

    def var(self) -> np.ndarray: ...

    def features(self, spec: Any = None) -> np.ndarray:
        """A fixed-length float vector describing the belief (for the learned layer)."""


@dataclass(frozen=True)
class Budget:
    """How much search one decision gets: a number of simulations, seconds, or both (first hit wins).

    Attributes:
        simulations: maximum number of simulations, or None.
        seconds: maximum wall-clock seconds, or None.
    """

    simulations: int | None = None
    seconds: float | None = None

    def __post_init__(self):
        if self.simulations is None and self.seconds is None:
            raise ValueError("Budget needs simulations or seconds (got neither)")
        if self.simulations is not None and self.simulations < 1:
            raise ValueError(f"Budget.simulations must be >= 1, got {self.simulations}")
        if self.seconds is not None and not self.seconds > 0:
            raise ValueError(f"Budget.seconds must be > 0, got {self.seconds}")

    @classmethod
    def of(cls, budget: Budget | float | dict | None, default: Budget | None = None) -> Budget:
        """Coerce ``int`` (simulations), ``float`` (seconds) or a mapping into a Budget."""
        if budget is None:
            if default is None:
                raise ValueError("no budget given and the planner has no default budget")
            return default
        if isinstance(budget, Budget):
            return budget
        if isinstance(budget, bool):
            raise TypeError("a budget cannot be a bool")
        if isinstance(budget, int):
            return cls(simulations=budget)
        if isinstance(budget, float):
            return cls(seconds=budget)
        if hasattr(budget, "get"):
            return cls(simulations=budget.get("simulations"), seconds=budget.get("seconds"))
        raise TypeError(f"cannot make a Budget from {budget!r}")


@dataclass
class PlanResult:
    """What a planner returns for one decision.

    Attributes:
        action: the chosen action.
        q_values: shape (num_actions,), the root action values (NaN where illegal/unvisited).
        visits: shape (num_actions,), root visit counts (0 where illegal).
        simulations: simulations run for this decision.
        seconds: wall-clock seconds spent.
        value: the root value estimate (max over visited Q).
        info: free-form extras (tree size, reuse, ...).
    """

    action: int
    q_values: np.ndarray
    visits: np.ndarray
    simulations: int
    seconds: float
    value: float = float("nan")
    info: dict = field(default_factory=dict)


@runtime_checkable
class Planner(Protocol):
    """Chooses actions; never updates the real belief itself."""

    def plan(
        self, s: Hashable, belief: Belief, budget: Budget | float | None = None, steps_left: int | None = None
    ) -> PlanResult:
        """Choose an action; ``steps_left`` is the number of decisions left when that is known
        (not the search depth, which is a planner setting: ``MCTSSettings.max_depth``)."""

    def advance(self, a: int, o: Hashable) -> None:
        """Tell the planner the real step taken (for tree re-use); may be a no-op."""

    def reset(self) -> None:
        """Forget everything from the previous episode."""


@dataclass
class Problem:
    """Everything an episode needs: the planning model, the true world, the prior, the start.

    The true world (``env``) may differ from the planner's ``model`` (seed Ch.4 Fig. 3 plans with
    a wrong fatigue model); by default it is the same object.

    Attributes:
        name: a short label (the domain's config name).
        model: the planning model (a Model).
        prior: the initial belief over the hidden part (a Belief bound to ``model``).
        initial_state: the observable start state ``s0``.
        sample_hidden: ``rng -> x0``, the true hidden start of one episode (np.random.Generator).
        max_steps: episode cut-off.
        finite_horizon: the return counts exactly ``max_steps`` decisions, so planners are told
            the steps left (``plan(..., steps_left=...)``) and plan to that horizon.
        timeout_is_failure: whether reaching ``max_steps`` without ``done`` is a failure (an SSP
            mission that never ends) or just the horizon of a continuing problem (Tiger).
        env: the true world's generative model (default ``model``).
        info: free-form metadata (maps, parameter values) for logs and figures.
    """

    name: str
    model: Any
    prior: Any
    initial_state: Hashable
    sample_hidden: Any
    max_steps: int
    timeout_is_failure: bool = True
    finite_horizon: bool = False
    env: Any = None
    info: dict = field(default_factory=dict)

    def __post_init__(self):
        if self.env is None:
            self.env = self.model
        if self.max_steps < 1:
            raise ValueError(f"Problem.max_steps must be >= 1, got {self.max_steps}")


def truncate_problem(problem: Problem, horizon: int) -> Problem:
    """The finite-horizon version of ``problem``: exactly ``horizon`` decisions, no failure.

    Used for the exact-solver instances (a truncated UAV mission, ...) and as a Hydra factory:
    ``factory: {_target_: hybridsa.types.truncate_problem, horizon: 12, problem: {_target_: ...}}``.
    """
    from dataclasses import replace

    if horizon < 1:
        raise ValueError(f"horizon must be >= 1, got {horizon}")
    return replace(
        problem,
        max_steps=int(horizon),
        finite_horizon=True,
        timeout_is_failure=False,
        name=f"{problem.name}-h{horizon}",
    )


# --- index range checks ------------------------------------------------------------------------------------------
# Range checks for the indices a caller hands a model's ``step``/``likelihood`` or a belief's ``update``.
#
# Python wraps negative list indices and a flat row index ``(s * X + x) * A + a`` with ``a >= A``
# lands on another state's row, so an unchecked ``step(s=0, x=0, a=3)`` on Tiger silently returns
# the tiger moving.  The models therefore look their rows up by the tuple ``(s, x, a)`` in a dict:
# an out-of-range index simply misses, and only then are the indices examined, here, to say which
# one is wrong.  On the hot path that costs a tuple and a hash instead of the flat-index arithmetic:
# ~+25 ns a call of TabularPOMDP.step in isolation, within the noise (~1-4 %) of a 20,000-simulation
# Python-engine Tiger search (measured on the shared 2-core test machine).


class IndexRangeError(ValueError, IndexError):
    """An action, state, hidden state or observation index outside its range (or not an integer).

    Both a ValueError (a bad argument) and an IndexError (what an unchecked list lookup raised
    for an index past the end), so existing handlers of either keep working.
    """


def check_index(value, n: int, what: str, where: str) -> int:
    """``value`` as an int in ``[0, n)``.

    Args:
        value: the index given (an int, a numpy integer or a bool).
        n: the size of its range.
        what: its name in the message, e.g. "action a".
        where: the caller, e.g. "TabularPOMDP.step".

    Raises:
        IndexRangeError: naming ``where``, ``what``, the value and the valid range.
    """
    try:
        i = operator.index(value)
    except TypeError:
        raise IndexRangeError(f"{where}: {what} = {value!r} is not an integer index in 0..{n - 1}") from None
    if not 0 <= i < n:
        raise IndexRangeError(f"{where}: {what} = {value!r} is out of range 0..{n - 1}")
    return i


def check_indices(where: str, *checks: tuple) -> None:
    """Run :func:`check_index` on each ``(value, n, what)``; the first bad one raises."""
    for value, n, what in checks:
        check_index(value, n, what, where)


def bad_indices(where: str, *checks: tuple, missing: str = "no such row") -> IndexRangeError:
    """The error for a lookup that missed: the first bad ``(value, n, what)``, or ``missing``.

    For ``raise bad_indices(...)`` after a dict miss: the miss proves something is wrong even when
    every index is in range (e.g. an action with no row in that state), so this always returns
    an error, then worded ``missing`` followed by the values.
    """
    try:
        check_indices(where, *checks)
    except IndexRangeError as err:
        return err
    vals = ", ".join(f"{what} = {value!r}" for value, _n, what in checks)
    return IndexRangeError(f"{where}: {missing} ({vals})")
