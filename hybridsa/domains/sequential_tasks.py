"""Sequential tasks (seed Ch.7 §6.1, Fig. 2): K robots, N tasks each, one human of unknown skill θ.

Robot i works through its tasks in order.  On task j it either attempts the task itself (known
success probability) or asks the human (success probability a linear polynomial in θ ∈ [0, 1]).
Success pays ``+reward_j``, failure ``-reward_j``; after task N the robot is absorbed (zero
reward).  γ = 1.  All robots act at every step, so the human's observations on one robot's tasks
inform the others' later decisions — which is what the domain is built to show.

The seed fixes the *shape* (80% of robot 1's tasks low reward with human success 0.1 + 0.9θ,
20% of robot 2's tasks high reward with 0.05 + 0.8θ) but not the other tasks, the rewards or the
robots' success rates.  Ours (all overridable):

=============  ==========  =============  ==========================
task kind      reward ±    robot success  human success
=============  ==========  =============  ==========================
low (robot 1)  0.1         0.6            0.1 + 0.9θ   (mean 0.55)
high (robot 2) 1.0         0.5            0.05 + 0.8θ  (mean 0.45)
plain          0.1         0.7            0.3 + 0.4θ   (mean 0.5)
=============  ==========  =============  ==========================

so at the prior mean the robot is better on every task (a myopic system never asks the human),
while a human with θ > 0.5625 beats the robot on robot 2's high-reward tasks: learning θ on robot
1's cheap, very informative tasks (one observation removes 0.023 of the prior variance 0.083 —
about the expected loss 0.01 of asking the human there) pays off on robot 2's.  Robots beyond
the second alternate the two patterns (the K = 3 timing instance).

Robot state ``2 j + b``: before task j (``j = N``: done), ``b`` the last outcome (1 = success), so
the observation reveals the human's outcome.  Action 0: the robot attempts; 1: the human does.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hybridsa.beliefs.bernstein import BernsteinPoly
from hybridsa.models.multirobot import JointSAModel, RobotSA, joint_state
from hybridsa.types import Problem


@dataclass(frozen=True)
class TaskKind:
    """Attributes: reward (± on success/failure), robot success probability, human success
    ``human0 + human1 * θ``."""

    reward: float
    robot: float
    human0: float
    human1: float


LOW = TaskKind(0.1, 0.6, 0.1, 0.9)
HIGH = TaskKind(1.0, 0.5, 0.05, 0.8)
PLAIN = TaskKind(0.1, 0.7, 0.3, 0.4)


def _spread(num_tasks: int, count: int) -> list[int]:
    """``count`` task positions spread over the second half backwards from the last task."""
    if count <= 0:
        return []
    step = max(num_tasks // count, 1)
    return sorted({num_tasks - 1 - i * step for i in range(count)})


def task_list(robot: int, num_tasks: int, low=LOW, high=HIGH, plain=PLAIN) -> list[TaskKind]:
    """Robot ``robot``'s tasks: even robots 80% low (rest plain), odd robots 20% high (rest plain)."""
    if robot % 2 == 0:
        plains = set(_spread(num_tasks, num_tasks - round(0.8 * num_tasks)))
        return [plain if j in plains else low for j in range(num_tasks)]
    highs = set(_spread(num_tasks, round(0.2 * num_tasks)))
    return [high if j in highs else plain for j in range(num_tasks)]


def sequential_robot(tasks: list[TaskKind], name: str = "robot") -> RobotSA:
    """One robot's SA model (Def. 4.1) for the task list: states ``2 j + b``, actions robot / human."""
    N = len(tasks)
    rows, rewards, outcome = {}, {}, {}
    for j, t in enumerate(tasks):
        ok, bad = 2 * (j + 1) + 1, 2 * (j + 1)
        h = BernsteinPoly.linear(t.human0, [t.human1])
        for b in (0, 1):
            s = 2 * j + b
            rows[(s, 0)] = {ok: t.robot, bad: 1.0 - t.robot}
            rows[(s, 1)] = {ok: h, bad: 1.0 - h}
            for a in (0, 1):
                rewards[(s, a)] = 0.0
                outcome[(s, a, ok)], outcome[(s, a, bad)] = t.reward, -t.reward
    return RobotSA(2 * N + 2, 1, rows, rewards, outcome, domain="box", dim=1, name=name)


def make_sequential_model(num_robots: int = 2, num_tasks: int = 10) -> JointSAModel:
    """The joint model of ``num_robots`` robots with ``num_tasks`` tasks each (θ ~ U[0, 1] prior)."""
    if num_robots < 1 or num_tasks < 1:
        raise ValueError(f"need num_robots >= 1 and num_tasks >= 1, got {num_robots}, {num_tasks}")
    robots = [sequential_robot(task_list(i, num_tasks), name=f"robot{i + 1}") for i in range(num_robots)]
    return JointSAModel(robots)


def make_sequential_problem(num_robots: int = 2, num_tasks: int = 10, name: str | None = None) -> Problem:
    """Hydra factory: the sequential-task Problem (finite horizon ``num_tasks``, θ ~ U[0, 1]).

    ``make_sequential_problem(1, 6)`` and ``make_sequential_problem(2, 3)`` are the instances the
    exact solver handles (``conf/domain/seq_1x6.yaml``, ``seq_2x3.yaml``).
    """
    model = make_sequential_model(num_robots, num_tasks)

    def sample_hidden(rng: np.random.Generator):
        return [float(rng.random())]  # the human's true θ, uniform as the prior

    return Problem(
        name or f"seq_{num_robots}x{num_tasks}",
        model,
        model.exact_belief(),
        joint_state(model.robots, [0] * num_robots),
        sample_hidden,
        max_steps=num_tasks,
        timeout_is_failure=False,
        finite_horizon=True,
        info={"tasks": [[k.reward for k in task_list(i, num_tasks)] for i in range(num_robots)]},
    )
