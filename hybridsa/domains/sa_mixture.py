"""Shared autonomy with a human who is a mixture of N MDPs (seed Ch.5 §5.2 and Ch.4 §4.1).

A task chain: tasks ``j = 0..K-1`` done in order; before each attempt the agent hands control to
the **human** (action 0) or the **robot** (action 1).  The human acts as the linear combination
``T_human = Σ_i θ_i T_i`` of N Markov chains (profiles), θ on the (N-1)-simplex (§5.2); the
robot's transitions are known.  A human attempt at task j succeeds with probability
``Σ_i θ_i q_i(type_j)``; a failure leaves task j to do again and costs ``fail_penalty`` more.

Observable states ``4 j + status`` (j = K: all done, terminal): status 0 ready (the start),
1 after a human success, 2 after a human failure (the seed's fail state ``f_j``), 3 after a
robot step.  The status only records what happened last, so the same state space
serves the SO-SAS (whose reward ``R^E(s, s')`` may only depend on the transition, seed Ch.4
Def. 6) and the simplex HP²-MDP.

* :func:`make_sa_simplex_problem` -- §5.2 as a simplex HP²-MDP (default N = 3 profiles over two
  task types: an expert, one poor at fine tasks, one poor at gross tasks).
* :func:`make_lincomb_problem` -- §4.1's example, "lincomb_41": MC_1 fails a task with
  probability 0.1, MC_2 with 0.9, the true human is ``0.625 MC_1 + 0.375 MC_2`` (fails with
  0.4).  These numbers are recovered from the seed's text, Figure 4.1 being absent: with a
  uniform prior the predictive failure probability 0.5 (0.1 + 0.9) after one failure becomes
  B = (0.1, 0.9) and predicts 0.1·0.1 + 0.9·0.9 = 0.82 for the next task, and the true human
  fails with 0.625·0.1 + 0.375·0.9 = 0.4, all as the seed states.  The SO-SAS
  (:func:`lincomb_sosas`) believes the human *is* MC_1 or MC_2; the simplex HP²-MDP
  (:func:`make_lincomb_problem`) believes it is a mixture.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from hybridsa.models.memo import per_model
from hybridsa.models.mixture import dirichlet_hidden, mixture_hppmdp
from hybridsa.models.momdp import SOSAS, Operator, StateSpace
from hybridsa.types import ModelError, Problem

HUMAN, ROBOT = 0, 1
READY, H_OK, H_FAIL, R_DONE = 0, 1, 2, 3
DEFAULT_PROFILES = ((0.95, 0.95), (0.4, 0.9), (0.9, 0.4))  # success per task type: expert, poor-fine, poor-gross
LINCOMB_FAIL = (0.1, 0.9)  # P(fail) of MC_1, MC_2 (seed Ch.4 §4.1)
LINCOMB_TRUE = (0.625, 0.375)  # the true human's weights (seed eq. 4.1)


class TaskChain:
    """The task-chain geometry, component tables and costs.

    Args:
        human_success: (N, types) success probability of each human profile per task type.
        task_types: type index of each task, length K.
        robot_success: success probability of the robot per task type (a failure: robot retries).
        human_cost, robot_cost: cost of one attempt; fail_penalty: extra cost of a human failure.

    Raises:
        ModelError: a probability outside [0, 1], a type index out of range, or K = 0.
    """

    def __init__(
        self,
        human_success,
        task_types: Sequence[int],
        robot_success,
        human_cost: float = 1.0,
        robot_cost: float = 2.0,
        fail_penalty: float = 2.0,
    ):
        self.q = np.atleast_2d(np.asarray(human_success, dtype=float))
        self.types = [int(t) for t in task_types]
        self.r = np.atleast_1d(np.asarray(robot_success, dtype=float))
        n_types = self.q.shape[1]
        if not self.types:
            raise ModelError("a task chain needs at least one task")
        if self.r.shape != (n_types,):
            raise ModelError(f"robot_success needs {n_types} entries (one per task type), got {self.r.shape}")
        for name, arr in (("human_success", self.q), ("robot_success", self.r)):
            if np.any((arr < 0) | (arr > 1)):
                raise ModelError(f"{name} must lie in [0, 1], got {arr.tolist()}")
        bad = [t for t in self.types if not 0 <= t < n_types]
        if bad:
            raise ModelError(f"task type {bad[0]} is not one of 0..{n_types - 1}")
        self.K, self.N = len(self.types), self.q.shape[0]
        self.human_cost, self.robot_cost, self.fail_penalty = float(human_cost), float(robot_cost), float(fail_penalty)
        self.S = 4 * (self.K + 1)  # states 4K + status are "all done" (terminal)

    def state(self, j: int, status: int) -> int:
        return 4 * min(j, self.K) + status

    def task_of(self, s: int) -> int:
        return s // 4

    def is_done(self, s: int) -> bool:
        return s >= 4 * self.K

    @property
    def terminal(self) -> np.ndarray:
        """(S,) bool: the "all done" states."""
        return np.arange(self.S) >= 4 * self.K

    def component(self, i: int) -> np.ndarray:
        """T_i: (S, 2, S), the chain when the human is profile i (robot rows identical in all)."""
        T = np.zeros((self.S, 2, self.S))
        for s in range(self.S):
            if self.is_done(s):
                T[s, :, s] = 1.0
                continue
            j = self.task_of(s)
            q, r = self.q[i, self.types[j]], self.r[self.types[j]]
            T[s, HUMAN, self.state(j + 1, H_OK)] += q
            T[s, HUMAN, self.state(j, H_FAIL)] += 1.0 - q
            T[s, ROBOT, self.state(j + 1, R_DONE)] += r
            T[s, ROBOT, self.state(j, R_DONE)] += 1.0 - r
        return T

    def reward_matrix(self) -> np.ndarray:
        """R^E(s, s') (S, S): the cost of the step that leads to s' (its status says who acted)."""
        cost = {
            READY: 0.0,
            H_OK: -self.human_cost,
            H_FAIL: -self.human_cost - self.fail_penalty,
            R_DONE: -self.robot_cost,
        }
        R = np.array([[cost[s2 % 4] for s2 in range(self.S)]] * self.S)
        R[self.terminal] = 0.0  # nothing follows a terminal state
        return R

    def hppmdp(self, components=None):
        """The simplex HP²-MDP over ``components`` (default all N profiles)."""
        comps = range(self.N) if components is None else components
        R = np.zeros((self.S, 2))
        R[:, HUMAN], R[:, ROBOT] = -self.human_cost, -self.robot_cost
        outcome = {
            (s, HUMAN, self.state(self.task_of(s), H_FAIL)): -self.fail_penalty
            for s in range(self.S)
            if not self.is_done(s) and self.fail_penalty
        }
        m = mixture_hppmdp([self.component(i) for i in comps], R, terminal=self.terminal, outcome_rewards=outcome)
        m.info = {
            "tasks": self.K,
            "types": list(self.types),
            "human_success": self.q.tolist(),
            "robot_success": self.r.tolist(),
        }
        return m


def _chain_problem(chain: TaskChain, name: str, max_steps: int | None, sample_hidden) -> Problem:
    model = chain.hppmdp()
    return Problem(
        name=name,
        model=model,
        prior=model.exact_belief(),
        initial_state=chain.state(0, READY),
        sample_hidden=sample_hidden,
        max_steps=max_steps or 3 * chain.K,
        timeout_is_failure=True,
        info=dict(model.info),
    )


def make_sa_simplex_problem(
    human_success=DEFAULT_PROFILES,
    task_types: Sequence[int] = (0, 1, 0, 1, 0, 1),
    robot_success=(0.9, 0.9),
    human_cost: float = 1.0,
    robot_cost: float = 2.0,
    fail_penalty: float = 2.0,
    max_steps: int | None = None,
) -> Problem:
    """§5.2: the SA system as a simplex HP²-MDP, θ ~ Dirichlet(1, ..., 1) over the N profiles."""
    chain = TaskChain(human_success, task_types, robot_success, human_cost, robot_cost, fail_penalty)
    return _chain_problem(chain, "sa_simplex", max_steps, dirichlet_hidden(chain.N))


def lincomb_chain(num_tasks: int = 6, robot_cost: float = 2.0, fail_penalty: float = 2.0) -> TaskChain:
    """§4.1's two MCs as a task chain: human success 0.9 (MC_1) / 0.1 (MC_2), robot always succeeds."""
    q = [[1.0 - LINCOMB_FAIL[0]], [1.0 - LINCOMB_FAIL[1]]]
    return TaskChain(q, [0] * num_tasks, [1.0], 1.0, robot_cost, fail_penalty)


def make_lincomb_problem(
    num_tasks: int = 6,
    robot_cost: float = 2.0,
    fail_penalty: float = 2.0,
    max_steps: int | None = None,
    true_theta=LINCOMB_TRUE,
) -> Problem:
    """§4.1 as a simplex HP²-MDP; the true human is fixed at ``true_theta`` (default 0.625, 0.375)."""
    th = np.asarray(true_theta, dtype=float)
    if th.shape != (2,) or np.any(th < 0) or abs(th.sum() - 1.0) > 1e-9:
        raise ModelError(f"true_theta must be a point of the 1-simplex (2 weights summing to 1), got {true_theta}")
    prob = _chain_problem(
        lincomb_chain(num_tasks, robot_cost, fail_penalty), "lincomb_41", max_steps, lambda rng: th.tolist()
    )
    prob.info["lincomb"] = {
        "num_tasks": int(num_tasks),
        "robot_cost": float(robot_cost),
        "fail_penalty": float(fail_penalty),
    }
    return prob


def lincomb_sosas(num_tasks: int = 6, robot_cost: float = 2.0, fail_penalty: float = 2.0):
    """§4.1 as the SO-SAS: the human *is* MC_1 or MC_2 (static profiles, uniform prior).

    Returns:
        the compiled SO-SAS (:class:`~hybridsa.models.momdp.CompiledSOSAS`); its states and
        actions are those of :func:`make_lincomb_problem`'s model.
    """
    chain = lincomb_chain(num_tasks, robot_cost, fail_penalty)
    space = StateSpace({"s": list(range(chain.S))})
    human = Operator(
        "human", ["MC1", "MC2"], np.stack([chain.component(0)[:, HUMAN], chain.component(1)[:, HUMAN]]), human=True
    )
    robot = Operator("robot", ["robot"], chain.component(0)[:, ROBOT][None])
    return SOSAS(
        space,
        [human, robot],
        chain.reward_matrix(),
        chain.state(0, READY),
        [np.array([0.5, 0.5]), np.array([1.0])],
        terminal=chain.terminal,
        info={"tasks": chain.K},
    ).compile()


def lincomb_sosas_model(problem: Problem):
    """The SO-SAS (:func:`lincomb_sosas`) of a :func:`make_lincomb_problem` problem, for
    ``planners.factory.mcts(model=...)``: the same chain, the human MC_1 *or* MC_2.

    Raises:
        ModelError: if ``problem`` was not made by :func:`make_lincomb_problem`.
    """
    params = problem.info.get("lincomb")
    if params is None:
        raise ModelError(f"lincomb_sosas_model needs a make_lincomb_problem problem, got {problem.name!r}")
    # One per problem model: the planner (``mcts(model=...)``) and its belief (``PlannerConfig.belief``) must share
    # it, and eval builds both every episode.
    return per_model(problem.model, "lincomb_sosas", lambda: lincomb_sosas(**params))


def lincomb_sosas_belief(problem: Problem, seed: int = 0):
    """The SO-SAS prior (uniform over {MC_1, MC_2}) as the planner's real belief (``seed`` unused: exact)."""
    return lincomb_sosas_model(problem).prior_belief()
