"""Dahiya et al.'s allocation of human help, as the seed describes it (Ch.7 §6.2.2): a Whittle index.

Each robot's MDP takes the human's success probabilities as *known* — here the prior mean of θ —
and follows a fixed route: the autonomy-only optimal action in every state (the seed's
"path found by solving the MDP where we only consider autonomous actions"); the human can take
over that same move (or the recovery in a fail state).  The index of state s is the extra cost
λ on human actions at which the robot becomes indifferent between the human and itself at s:

    W(s) = λ*  with  max_h Q_λ(s, h) = max_a Q_λ(s, a),   Q_λ: the MDP with human rewards - λ.

Indices are computed offline (value iteration on a grid of λ, the crossing interpolated) and the
controller gives the human to the robot with the highest positive index (ties: the lowest index);
the others act autonomously.  Nothing is learned online — which is the difference the seed's
experiment measures.
"""

from __future__ import annotations

import numpy as np

from hybridsa.models.multirobot import JointSAModel, RobotSA
from hybridsa.planners.solvers.autonomy import autonomy_policy


def _solve(
    T: np.ndarray,
    R: np.ndarray,
    legal: np.ndarray,
    terminal: np.ndarray,
    gamma: float,
    V0: np.ndarray | None = None,
    tol: float = 1e-9,
    max_iter: int = 100_000,
) -> np.ndarray:
    """Q (S, A) of a tabular MDP by value iteration; -inf where illegal, 0 at terminals."""
    V = np.zeros(T.shape[0]) if V0 is None else V0.copy()
    for _ in range(max_iter):
        Q = np.where(legal, R + gamma * (T @ V), -np.inf)
        Q[terminal] = 0.0
        V2 = Q.max(axis=1)
        if np.max(np.abs(V2 - V)) < tol:
            return Q
        V = V2
    raise RuntimeError(f"value iteration did not converge in {max_iter} sweeps")


def route_mdp(robot: RobotSA, theta) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Dahiya's MDP of ``robot``: known human θ, actions restricted to the autonomy-only route.

    Returns:
        ``(T (S, A, S), R (S, A), legal (S, A), route (S,))``: ``route[s]`` the robot's choice.
    """
    mdp = robot.known_human_mdp(theta)
    route = autonomy_policy(robot)
    legal = np.zeros_like(mdp.legal)
    for s in range(robot.num_states):
        if robot.model.is_terminal(s):
            continue
        c = int(route[s])
        legal[s, c] = True
        if c + robot.num_auto in robot.human_actions(s):
            legal[s, c + robot.num_auto] = True
        else:  # the human cannot make the robot's move here: let them do whatever they can
            for a in robot.human_actions(s):
                legal[s, a] = True
    return mdp.T, mdp.R, legal, route


def whittle_indices(robot: RobotSA, theta, lambda_max: float | None = None, grid: int = 100) -> np.ndarray:
    """Whittle index per state of ``robot`` with the human's θ known, shape (S,).

    Args:
        robot: the single-robot SA model.
        theta: the human's parameters (Dahiya: assumed known; we pass the prior mean).
        lambda_max: largest extra human cost tried (default: 4 x the largest |reward|, x 10).
        grid: λ grid points; the crossing is linearly interpolated between them.

    Returns:
        W (S,): the indifference cost λ* (> 0: the human helps at s); where even λ = 0 prefers
        the robot, the (negative) advantage ``max_h Q_0 - max_a Q_0``; ``-inf`` where no human action.
    """
    T, R, legal, _ = route_mdp(robot, theta)
    human = np.zeros(R.shape[1], dtype=bool)
    human[robot.num_auto :] = True
    term = robot.model.terminal
    gamma = robot.model.discount
    if lambda_max is None:
        lambda_max = 40.0 * max(1.0, float(np.abs(R).max()))
    lams = np.linspace(0.0, lambda_max, grid)
    adv = np.empty((grid, R.shape[0]))
    V = None
    for k, lam in enumerate(lams):
        Q = _solve(T, R - lam * human, legal, term, gamma, V0=V)
        V = Q.max(axis=1)
        qh = np.where(legal & human, Q, -np.inf).max(axis=1)
        qa = np.where(legal & ~human, Q, -np.inf).max(axis=1)
        with np.errstate(invalid="ignore"):
            adv[k] = qh - qa
    W = np.full(R.shape[0], -np.inf)
    for s in range(R.shape[0]):
        f = adv[:, s]
        if term[s] or not np.isfinite(f[0]):
            continue
        if f[0] <= 0:
            W[s] = f[0]
            continue
        neg = np.flatnonzero(f <= 0)
        if not len(neg):
            W[s] = lambda_max
            continue
        k = neg[0]
        W[s] = lams[k - 1] + (lams[k] - lams[k - 1]) * f[k - 1] / (f[k - 1] - f[k])
    return W


class WhittlePolicy:
    """Dahiya et al.'s controller on a :class:`JointSAModel` (a fixed policy: ``hybridsa.planners.make.fixed_policy``).

    Args:
        model: the joint model; every robot's index table is computed here, offline.
        theta: the human's assumed-known θ (default: the mean of the model's prior).
        lambda_max / grid: see :func:`whittle_indices`.
    """

    def __init__(self, model: JointSAModel, theta=None, lambda_max: float | None = None, grid: int = 100):
        if not isinstance(model, JointSAModel):
            raise TypeError(f"WhittlePolicy needs a JointSAModel, got {type(model).__name__}")
        self.model = model
        self.theta = list(model.exact_belief().mean() if theta is None else np.asarray(theta, dtype=float))
        # Offline tables are a function of (model, θ, λ grid): cached on the model, since the eval
        # loop builds a new policy object per episode.
        cache = model.__dict__.setdefault("_whittle_cache", {})
        key = (tuple(self.theta), lambda_max, grid)
        if key not in cache:
            cache[key] = (
                [whittle_indices(r, self.theta, lambda_max, grid) for r in model.robots],
                [route_mdp(r, self.theta)[3] for r in model.robots],
            )
        self.indices, self.routes = cache[key]

    def act(self, s: tuple, belief=None, rng=None) -> int:
        m = self.model
        best, winner = 0.0, None
        choices = [0] * m.K
        for i, (r, si) in enumerate(zip(m.robots, s)):
            if r.model.is_terminal(si):
                continue
            choices[i] = int(self.routes[i][si])
            w = self.indices[i][si]
            if w > best:  # strict: ties go to the lowest index
                best, winner = w, i
        if winner is not None:
            r, si = m.robots[winner], s[winner]
            c = choices[winner]
            if c + r.num_auto not in r.human_actions(si):
                c = r.human_actions(si)[0] - r.num_auto
            choices[winner] = c
        return m.encode(winner, choices)
