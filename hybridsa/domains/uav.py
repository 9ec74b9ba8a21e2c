"""UAV surveillance (seed Ch.4 Examples 1-5, after Feng et al. 2016) as a SO-SAS.

A UAV must take a good photo at each of four waypoints; a human (alert or tired) or the
autonomy flies it.  Good-photo probabilities: 0.9 alert human, 0.3 tired human, 0.6 autonomy.

The map (the seed does not give one in text).  The four waypoints sit at the corners of a square
and are visited in tour order W1 -> W2 -> W3 -> W4 (one leg each)::

    W1 ---- W2
            |
    W4 ---- W3

The UAV starts at W1 with no photo.  Each step the operator in control does one task:

* at a waypoint without a good photo it takes a photo there (reward -20, the seed's "retake");
* at a waypoint with a good photo it flies the next leg and photographs on arrival (reward -60,
  "moves to another node"); if the next waypoint already has a good photo it only flies.

A photo is good with the operator's profile probability.  The states with all four good photos
are absorbing with zero reward, so the cheapest mission costs 20 + 3*60 = 200 petrol.  The
state space is the seed's S^Nodes x GP_1 x .. x GP_4 (64 states; unreachable ones included).
The legs close the square (W4 -> W1) only so that every state has a defined transition.

Fatigue (eq. 2): while in control, an alert human becomes tired with probability
``1 - (1/2)^(1/n_f)`` per task (so half of humans are tired after n_f tasks); tired is absorbing;
the dormant human does not recover (Feng et al. have no recovery).  The agent starts certain that
the human is alert (Example 5).

Smaller instances for exact solvers: ``num_waypoints`` (1-4) and the step limit ``max_steps``.
"""

from __future__ import annotations

import numpy as np

from hybridsa.models.momdp import SOSAS, CompiledSOSAS, Operator, StateSpace
from hybridsa.types import ModelError, Problem

HUMAN, AUTO = 0, 1  # actions: who flies the next task
ALERT, TIRED = 0, 1  # human profile states
P_GOOD = {"alert": 0.9, "tired": 0.3, "auto": 0.6}
RETAKE_COST, MOVE_COST = 20.0, 60.0


def fatigue_probability(n_f: float) -> float:
    """P(alert -> tired) per task in control, eq. 2: ``1 - (1/2)^(1/n_f)``."""
    if not n_f > 0:
        raise ModelError(f"the fatigue parameter n_f must be > 0, got {n_f}")
    return 1.0 - 0.5 ** (1.0 / n_f)


def uav_space(num_waypoints: int = 4) -> StateSpace:
    """S^E = nodes x GP_1 x ... x GP_n, with nodes "W1".."Wn"."""
    if not 1 <= num_waypoints <= 6:
        raise ModelError(f"num_waypoints must be in 1..6, got {num_waypoints}")
    factors = {"node": [f"W{i + 1}" for i in range(num_waypoints)]}
    factors.update({f"GP{i + 1}": (0, 1) for i in range(num_waypoints)})
    return StateSpace(factors)


def photo_model(space: StateSpace, p_good: float) -> np.ndarray:
    """The environment MC of an operator whose photos are good with ``p_good``, shape (S, S).

    Absorbing states (all photos good) are self-loops here; the SO-SAS makes them terminal.
    """
    n = len(space.values[0])
    P = np.zeros((space.size, space.size))
    for state in space:
        s = space.encode(state)
        node, gp = int(state[0][1:]) - 1, list(state[1:])
        if all(gp):
            P[s, s] = 1.0
            continue
        target = node if not gp[node] else (node + 1) % n  # retake here, or fly the next leg
        if gp[target]:
            P[s, space.encode((f"W{target + 1}", *gp))] = 1.0
            continue
        good = list(gp)
        good[target] = 1
        P[s, space.encode((f"W{target + 1}", *good))] += p_good
        P[s, space.encode((f"W{target + 1}", *gp))] += 1.0 - p_good
    return P


def uav_reward(space: StateSpace, retake_cost: float = RETAKE_COST, move_cost: float = MOVE_COST) -> np.ndarray:
    """R^E(s, s'): -retake_cost when the node stays, -move_cost when it changes, shape (S, S)."""
    node = np.array([space.decode(s)[0] for s in range(space.size)])
    return np.where(node[:, None] == node[None, :], -retake_cost, -move_cost)


def make_uav(
    n_f: float = 3.0,
    num_waypoints: int = 4,
    p_alert: float = P_GOOD["alert"],
    p_tired: float = P_GOOD["tired"],
    p_auto: float = P_GOOD["auto"],
    retake_cost: float = RETAKE_COST,
    move_cost: float = MOVE_COST,
) -> CompiledSOSAS:
    """The UAV SO-SAS MOMDP (Example 5), compiled.

    Args:
        n_f: the fatigue parameter of eq. 2 (the model's n_f^m, or the world's n_f^d).
        num_waypoints: 4 in the seed; fewer gives a small instance for exact solvers.

    Returns:
        a CompiledSOSAS with S = n * 2^n, X = 2 (alert, tired), A = 2 (human, auto), gamma = 1;
        ``info`` holds ``n_f`` and the action/profile indices used by the MDP baselines.
    """
    space = uav_space(num_waypoints)
    q = fatigue_probability(n_f)
    human = Operator(
        "human",
        ("alert", "tired"),
        np.stack([photo_model(space, p_alert), photo_model(space, p_tired)]),
        active=np.array([[1.0 - q, q], [0.0, 1.0]]),
        dormant=np.eye(2),
        human=True,
    )
    auto = Operator("auto", ("auto",), photo_model(space, p_auto)[None])
    gp = np.array([all(space.decode(s)[1:]) for s in range(space.size)])
    start = ("W1",) + (0,) * num_waypoints
    info = {
        "n_f": float(n_f),
        "human": HUMAN,
        "auto": AUTO,
        "alert": ALERT,
        "tired": TIRED,
        "num_waypoints": num_waypoints,
    }
    return SOSAS(
        space,
        [human, auto],
        uav_reward(space, retake_cost, move_cost),
        start,
        prior=[np.array([1.0, 0.0]), np.array([1.0])],
        discount=1.0,
        terminal=gp,
        info=info,
    ).compile()


def make_uav_problem(
    n_f_d: float = 3.0, n_f_m: float | str = "same", num_waypoints: int = 4, max_steps: int = 100
) -> Problem:
    """A UAV episode: the world fatigues with n_f^d, the planner's model with n_f^m.

    Args:
        n_f_d: the domain's (true) fatigue parameter.
        n_f_m: the model's fatigue parameter, or "same" (= n_f_d, the correct model of Fig. 2).
        num_waypoints: 4 in the seed.
        max_steps: step limit; an unfinished mission counts as failed.  A low limit with
            ``num_waypoints`` 1-2 gives the truncated instance an exact solver can handle.

    Returns:
        a Problem whose ``model`` uses n_f^m and whose ``env`` uses n_f^d; the human starts alert.
    """
    nf_m = float(n_f_d) if n_f_m in ("same", None) else float(n_f_m)
    model = make_uav(nf_m, num_waypoints)
    env = model if nf_m == float(n_f_d) else make_uav(float(n_f_d), num_waypoints)
    return Problem(
        name="uav",
        model=model,
        prior=model.prior_belief(),
        initial_state=model.sosas.initial_state,
        sample_hidden=lambda rng: ALERT,
        max_steps=max_steps,
        timeout_is_failure=True,
        env=env,
        info={"n_f_d": float(n_f_d), "n_f_m": nf_m, "num_waypoints": num_waypoints},
    )
