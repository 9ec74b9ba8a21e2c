"""A synthetic HP²-MDP family with N latent skills, for the Ch.5 scaling experiment.

Beyond the seed: the seed's claim is that particle beliefs need exponentially many samples as
the number N of latent parameters grows while the closed-form belief does not.  This family has
the same structure for every N (seed Ch.5 Sec. 5.2, a human and an autonomous operator):

* a sequence of ``num_tasks`` tasks; task k exercises skill ``i = k mod N`` (so each skill is
  seen ``num_tasks / N`` times and what is learnt on one task informs the later tasks of the
  same skill);
* in task k the agent assigns the **human** (success ``lo_k + (hi_k - lo_k) θ_i``, linear in
  the hidden skill θ_i ∈ [0, 1]) or the **robot** (known success ``r_k``); a failure repeats
  the task; every attempt costs 1; the episode ends after the last task;
* θ ~ U[0, 1]^N, independent, the exact prior uniform and factored per skill.

Every likelihood involves one θ_i, so the exact posterior is a product of N one-dimensional
Bernstein densities (cost linear in N), while M particles must cover [0, 1]^N.

Worked example: task 0 (skill 0) with ``lo = 0.1, hi = 0.95, r = 0.6``: the human succeeds with
``0.1 + 0.85 θ_0``, in Bernstein form ``[0.1, 0.95]``; after one human success the posterior of
θ_0 is ``(0.1 + 0.85 θ)/0.525``, mean ``(0.05 + 0.85/3)/0.525 = 0.635``.
"""

from __future__ import annotations

import numpy as np

from hybridsa.beliefs.bernstein import BernsteinPoly, FactoredPoly
from hybridsa.models.hppmdp import HPPMDP
from hybridsa.types import ModelError, Problem

HUMAN, ROBOT = 0, 1


def task_parameters(num_tasks: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Known per-task parameters ``(lo, hi, robot)``, shape (num_tasks,) each, from a fixed seed.

    The robot's success lies between the human's worst and best, so who should act depends on θ.
    """
    rng = np.random.default_rng(seed)
    lo = rng.uniform(0.05, 0.2, num_tasks)
    hi = rng.uniform(0.85, 0.98, num_tasks)
    robot = rng.uniform(0.45, 0.7, num_tasks)
    return lo, hi, robot


def make_skill_chain(num_params: int, num_tasks: int = 12, seed: int = 0, degree_cap: int | None = None) -> HPPMDP:
    """Build the chain: states 0..num_tasks (num_tasks is the terminal), actions human / robot.

    Raises:
        ModelError: ``num_params`` outside 1..num_tasks.
    """
    if not 1 <= num_params <= num_tasks:
        raise ModelError(f"num_params must lie in 1..num_tasks={num_tasks}, got {num_params}")
    lo, hi, robot = task_parameters(num_tasks, seed)
    rows, rewards = {}, {}
    for k in range(num_tasks):
        i = k % num_params
        ok = BernsteinPoly([lo[k], hi[k]], "box", 1)
        rows[(k, HUMAN)] = {k + 1: FactoredPoly({(i,): ok}, num_params), k: FactoredPoly({(i,): 1.0 - ok}, num_params)}
        rows[(k, ROBOT)] = {k + 1: float(robot[k]), k: 1.0 - float(robot[k])}
        rewards[(k, HUMAN)] = rewards[(k, ROBOT)] = -1.0
    m = HPPMDP(
        num_tasks + 1,
        2,
        rows,
        rewards,
        domain="box",
        dim=num_params,
        discount=1.0,
        groups=[[i] for i in range(num_params)],
        degree_cap=degree_cap,
    )
    m.info = {
        "num_params": num_params,
        "num_tasks": num_tasks,
        "lo": lo.tolist(),
        "hi": hi.tolist(),
        "robot": robot.tolist(),
    }
    return m


def make_skill_chain_problem(
    num_params: int = 2, num_tasks: int = 12, seed: int = 0, max_steps: int = 60, degree_cap: int | None = None
) -> Problem:
    """The chain as an episode: θ ~ U[0, 1]^N per run; failing to finish in ``max_steps`` fails."""
    model = make_skill_chain(num_params, num_tasks, seed, degree_cap)
    return Problem(
        name=f"skill_chain_n{num_params}",
        model=model,
        prior=model.exact_belief(),
        initial_state=0,
        sample_hidden=lambda rng: rng.random(num_params).tolist(),
        max_steps=max_steps,
        timeout_is_failure=True,
        finite_horizon=False,
        info={**model.info, "seed": seed},
    )
