"""The UAV with continuous, dynamic, hidden tiredness (seed Ch.6 §6.2, Fig. 3).

The map, state space and photo models are Ch.4's (:mod:`hybridsa.domains.uav`): four waypoints
toured W1 -> W4, one photo attempt per step; a photo is good with probability 0.9 (alert
human), 0.3 (tired human) or 0.6 (autonomy).  Ch.6 changes three things:

* the human's tiredness ``s_h ∈ [0, 1]`` is continuous: ``θ = (1 - s_h, s_h)`` mixes the alert
  and the tired behaviour MDPs (eq. 3), so a human photo is good with ``0.9 - 0.6 s_h``;
* after every human action ``Δs_h ~ N(1/n, σ²)``, clipped to [0, 1] (eq. 12); the start is
  known alert (``b_0(0) = 1``).  σ is not given by the seed; we use 0.1 (``sigma``);
* every step costs 60 ("-60 for every state visited"), γ = 1, and the mission ends when every
  waypoint has a good photo.

The ground truth is the cont-MOMDP with ``n = n_t``; the planners model it with ``n = n_m``
(cont-MOMDP + particle filter, POMCP) or learn it (BA-MOMDP on θ̃ ∈ {0, 1/3, 2/3, 1}, BAMCP).
The factories at the bottom are the Hydra targets of conf/planner/cont_momdp.yaml and
conf/planner/ba_momdp.yaml.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from hybridsa.beliefs.dirichlet import BAMOMDPBelief
from hybridsa.beliefs.particles import ParticleFilter
from hybridsa.domains.uav import AUTO, HUMAN, P_GOOD, photo_model, uav_reward, uav_space
from hybridsa.models.ba_momdp import BAMOMDP, SEED_LEVELS
from hybridsa.models.cont_momdp import ContMOMDP
from hybridsa.types import ModelError, Problem

STEP_COST = 60.0  # seed §6.2: -60 for every state visited
SIGMA = 0.1  # our choice: the seed does not state σ of eq. 12


def make_uav_continuous(
    n: float = 5.0,
    sigma: float = SIGMA,
    num_waypoints: int = 4,
    p_alert: float = P_GOOD["alert"],
    p_tired: float = P_GOOD["tired"],
    p_auto: float = P_GOOD["auto"],
    step_cost: float = STEP_COST,
) -> ContMOMDP:
    """The UAV SAS cont-MOMDP (Def. 6) whose human tires on average in ``n`` tasks.

    Cached (the model is read-only), so episodes and planners with the same parameters share it.

    Args:
        n: average human tasks to tiredness: the drift mean is ``μ = (-1/n, 1/n)``.
        sigma: σ of ``Δs_h ~ N(1/n, σ²)``.
        num_waypoints: 4 in the seed.

    Returns:
        a ContMOMDP with K = 2 (alert, tired), A = 2 (action 0 human, 1 autonomy), S = n·2^n.
    """
    if not n > 0:
        raise ModelError(f"n (average tasks to tiredness) must be > 0, got {n}")
    return _uav_continuous(
        float(n), float(sigma), int(num_waypoints), float(p_alert), float(p_tired), float(p_auto), float(step_cost)
    )


@lru_cache(maxsize=64)
def _uav_continuous(n, sigma, num_waypoints, p_alert, p_tired, p_auto, step_cost) -> ContMOMDP:
    space = uav_space(num_waypoints)
    human = np.stack([photo_model(space, p_alert), photo_model(space, p_tired)])[:, None]  # (2, 1, S, S)
    auto = photo_model(space, p_auto)[None]
    terminal = np.array([all(space.decode(s)[1:]) for s in range(space.size)])
    start = space.encode(("W1",) + (0,) * num_waypoints)
    info = {"n": float(n), "sigma": float(sigma), "num_waypoints": num_waypoints, "human": HUMAN, "auto": AUTO}
    model = ContMOMDP(
        human,
        np.array([-1.0 / n, 1.0 / n]),
        sigma,
        uav_reward(space, step_cost, step_cost),
        start,
        theta0=[1.0, 0.0],
        auto=auto,
        terminal=terminal,
        discount=1.0,
        info=info,
    )
    model.space = space
    return model


def _n_of(n_m, n_t: float) -> float:
    return float(n_t) if n_m in ("same", None) else float(n_m)


def make_uav_continuous_problem(
    n_t: float = 5.0,
    n_m: float | str = "same",
    sigma: float = SIGMA,
    num_waypoints: int = 4,
    max_steps: int = 100,
    num_particles: int = 200,
) -> Problem:
    """An episode of seed Fig. 3: the world tires with ``n_t``, the problem's model with ``n_m``.

    Args:
        n_t: the ground truth's average tasks to tiredness.
        n_m: the planning model's, or "same" (= n_t).
        sigma: σ of eq. 12 (world and models).
        max_steps: step limit; an unfinished mission is a failure.
        num_particles: particles of the default prior (planners build their own, seeded).

    Returns:
        a Problem with ``model`` the cont-MOMDP(n_m), ``env`` the cont-MOMDP(n_t), ``prior`` a
        particle filter at the known start θ = (1, 0), and ``info`` holding n_t, sigma etc.
    """
    nm = _n_of(n_m, n_t)
    model = make_uav_continuous(nm, sigma, num_waypoints)
    env = make_uav_continuous(float(n_t), sigma, num_waypoints)
    return Problem(
        name="uav_continuous",
        model=model,
        prior=model.particle_belief(num_particles, seed=0),
        initial_state=model.initial_state,
        sample_hidden=lambda rng: [1.0, 0.0],
        max_steps=max_steps,
        timeout_is_failure=True,
        env=env,
        info={"n_t": float(n_t), "n_m": nm, "sigma": float(sigma), "num_waypoints": num_waypoints},
    )


# ----- planning models and beliefs for the planner configs (factory.model / belief) -----


def cont_momdp_model(problem: Problem, n_m="same") -> ContMOMDP:
    """The planner's cont-MOMDP with ``n = n_m`` ("same": the world's n_t), on the problem's map."""
    info = problem.info
    return make_uav_continuous(_n_of(n_m, info["n_t"]), info["sigma"], info["num_waypoints"])


def cont_momdp_belief(
    problem: Problem, seed: int, n_m="same", num_particles: int = 200, jitter_var: float = 0.0
) -> ParticleFilter:
    """The particle filter of the cont-MOMDP with ``n = n_m``, its drift as the transition."""
    return cont_momdp_model(problem, n_m).particle_belief(num_particles, seed=seed, jitter_var=jitter_var)


@lru_cache(maxsize=16)
def _ba_model(n_t: float, sigma: float, num_waypoints: int, levels: tuple, top_k: int | None, prior: float) -> BAMOMDP:
    # The behaviours are n-free: any cont-MOMDP of this UAV gives the same BA-MOMDP.
    cont = make_uav_continuous(n_t, sigma, num_waypoints)
    tired = np.asarray(levels, dtype=float)
    return BAMOMDP(cont, np.column_stack([1.0 - tired, tired]), prior=prior, top_k=top_k)


def make_uav_ba_momdp(problem: Problem, levels=SEED_LEVELS, top_k: int | None = 100, prior: float = 1.0) -> BAMOMDP:
    """The UAV BA-MOMDP: tiredness levels ``levels`` (seed: 0, 1/3, 2/3, 1), uniform Dirichlet prior."""
    info = problem.info
    return _ba_model(
        info["n_t"], info["sigma"], info["num_waypoints"], tuple(float(v) for v in levels), top_k, float(prior)
    )


def ba_momdp_belief(
    problem: Problem, seed: int = 0, levels=SEED_LEVELS, top_k: int | None = 100, prior: float = 1.0
) -> BAMOMDPBelief:
    """The joint ``(θ̃, φ)`` belief at the known start (θ̃ = 0, zero counts), top-K monitored."""
    return make_uav_ba_momdp(problem, levels, top_k, prior).belief()


def make_uav_ba_problem(
    n_t: float = 5.0,
    sigma: float = SIGMA,
    num_waypoints: int = 4,
    max_steps: int = 100,
    levels=SEED_LEVELS,
    top_k: int | None = 100,
    prior: float = 1.0,
) -> Problem:
    """The episode of :func:`make_uav_continuous_problem` with the BA-MOMDP as the problem's model.

    For nets over Dirichlet counts (issue #20): the learned layer takes ``problem.model`` and
    ``problem.prior``, so here they are the BA-MOMDP and its joint ``(θ̃, φ)`` belief; the world
    (``env``) is still the continuous-tiredness cont-MOMDP(n_t).

    Returns:
        a Problem named "uav_continuous_ba".
    """
    base = make_uav_continuous_problem(n_t, "same", sigma, num_waypoints, max_steps, num_particles=1)
    model = make_uav_ba_momdp(base, levels, top_k, prior)
    return Problem(
        name="uav_continuous_ba",
        model=model,
        prior=model.belief(),
        initial_state=base.initial_state,
        sample_hidden=base.sample_hidden,
        max_steps=max_steps,
        timeout_is_failure=True,
        env=base.env,
        info={**base.info, "levels": [float(v) for v in levels], "top_k": top_k},
    )
