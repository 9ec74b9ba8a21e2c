"""Values and routes of a robot working alone (seed §5.2.1's V_i, Dahiya et al.'s route).

These solve the autonomy-only MDP of a :class:`hybridsa.models.multirobot.RobotSA` with value
iteration (or a finite horizon when the robot has ``autonomy_horizon``). They live with the
planners, not the model, so models never import a solver. Results are memoised per robot.
"""

from __future__ import annotations

import numpy as np

from hybridsa.models.mdp import TabularMDP
from hybridsa.models.memo import per_model
from hybridsa.planners.solvers.value_iteration import finite_horizon, value_iteration


def _values_q(robot, mdp: TabularMDP) -> tuple[np.ndarray, np.ndarray]:
    """``(V (S,), Q (S, A))`` of ``mdp`` (the last stage of a finite horizon)."""
    if robot.autonomy_horizon is None:
        res = value_iteration(mdp)
        return res.V, res.Q
    res = finite_horizon(mdp, robot.autonomy_horizon)
    return res.V[-1], res.Q[-1]


def autonomy_values(robot) -> np.ndarray:
    """``V_i(s)``, shape (S,): the value of robot ``robot`` finishing on autonomy alone (seed §5.2.1)."""
    return per_model(robot, "values", lambda: _values_q(robot, robot.autonomy_mdp)[0])


def autonomy_values_at(robot, rescue_theta) -> np.ndarray:
    """``V_i(s)``, shape (S,), with the human's rescues at ``rescue_theta`` (``RobotSA.autonomy_mdp_at``)."""
    return _values_q(robot, robot.autonomy_mdp_at(rescue_theta))[0]  # not memoised: callers cache by θ


def autonomy_policy(robot) -> np.ndarray:
    """The autonomy-only optimal *robot* action per state, shape (S,) (Dahiya et al.'s route)."""

    def compute():
        Q = _values_q(robot, robot.autonomy_mdp)[1].copy()
        Q[:, robot.num_auto :] = -np.inf
        return np.where(robot.model.terminal, 0, Q.argmax(axis=1))

    return per_model(robot, "policy", compute)
