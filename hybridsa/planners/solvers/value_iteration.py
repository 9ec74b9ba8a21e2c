"""Value iteration: discounted, stochastic-shortest-path (gamma = 1) and finite horizon.

Used for the autonomy-only value ``V_i(s)`` of Ch.7, the Feng et al. MDP baselines of Ch.4,
and as ground truth for the MCTS engine's tests.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hybridsa.models.mdp import TabularMDP


@dataclass
class VIResult:
    """Attributes:
    V: shape (S,) state values (finite horizon: shape (H+1, S), V[t] with t steps to go).
    Q: shape (S, A) (finite horizon: (H, S, A), Q[t-1] with t steps to go); -inf where illegal.
    policy: shape (S,) greedy actions (finite horizon: (H, S)).
    iterations: sweeps performed.
    residual: final max |V_k - V_{k-1}| (0 for finite horizon).
    """

    V: np.ndarray
    Q: np.ndarray
    policy: np.ndarray
    iterations: int
    residual: float


def _backup(mdp: TabularMDP, V: np.ndarray) -> np.ndarray:
    Q = mdp.R + mdp.discount * (mdp.T @ V)  # (S, A)
    Q = np.where(mdp.legal, Q, -np.inf)
    Q[mdp.terminal] = 0.0  # absorbing: no further reward
    return Q


def value_iteration(mdp: TabularMDP, epsilon: float = 1e-10, max_iterations: int = 100_000) -> VIResult:
    """Solve an infinite-horizon MDP to ``max |V_k - V_{k-1}| < epsilon``.

    With ``discount == 1`` this is an SSP: every proper policy must reach a terminal state.
    Improper policies (cycling forever with non-negative reward) make VI diverge or stall; the
    sweep cap turns that into a clear error rather than a hang.

    Raises:
        RuntimeError: if it has not converged within ``max_iterations`` sweeps.
    """
    V = np.zeros(mdp.num_states)
    for it in range(1, max_iterations + 1):
        Q = _backup(mdp, V)
        V_new = Q.max(axis=1)
        res = float(np.max(np.abs(V_new - V)))
        V = V_new
        if res < epsilon:
            return VIResult(V, Q, Q.argmax(axis=1), it, res)
    kind = "SSP (gamma=1): is every policy proper?" if mdp.discount == 1.0 else "discounted MDP"
    raise RuntimeError(
        f"value iteration did not converge in {max_iterations} sweeps (residual {res:.3g}) for this {kind}"
    )


def finite_horizon(mdp: TabularMDP, horizon: int, terminal_value: np.ndarray | None = None) -> VIResult:
    """Backward induction over ``horizon`` steps.

    Args:
        terminal_value: shape (S,) value when no steps remain (default zeros).
    """
    if horizon < 0:
        raise ValueError(f"horizon must be >= 0, got {horizon}")
    S, A = mdp.num_states, mdp.num_actions
    V = np.zeros((horizon + 1, S))
    if terminal_value is not None:
        V[0] = np.asarray(terminal_value, dtype=float)
        V[0][mdp.terminal] = 0.0
    Q = np.zeros((horizon, S, A))
    for t in range(1, horizon + 1):
        Q[t - 1] = _backup(mdp, V[t - 1])
        V[t] = Q[t - 1].max(axis=1)
    return VIResult(V, Q, Q.argmax(axis=2), horizon, 0.0)
