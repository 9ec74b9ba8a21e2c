"""Robot navigation with one shared human (seed Ch.7 §6.2.1, Fig. 4; after Dahiya et al.).

Each robot moves along edges between waypoints.  Attempting an edge costs 2; the robot may fail
and enter the edge's *fail state* (cost 4 on entering), where it cannot progress by itself: it
waits (cost 2 per step) until the human helps.  Human help costs 0.75 on top of the attempt.
Two edge types (seed Fig. 4a):

* **type I** — from the fail state the human drives the robot on to the end of the edge
  (success ``P_H^I``, else it stays failed);
* **type II** — from the fail state the human can only bring the robot back to the start of the
  edge (success ``Q_H``), where the robot (or the human) must attempt it again.

The human can also take an edge from its start (success ``P_H`` of its type, failure enters the
fail state).  The human's probabilities are linear in θ = (θ_I, θ_II) ∈ [0, 1]^2, drawn uniformly
per episode and hidden; the planners know the ranges (the uniform prior):
``P_H^I = 0.5 + 0.45 θ_I``, ``P_H^II = 0.3 + 0.5 θ_II``, ``Q_H = 0.5 + 0.4 θ_II`` by default; the
``human`` and ``robot`` arguments set other ranges (conf/domain/nav_*_hard, nav_*_wide).  The robot's
own success per edge is known, drawn with the map: U[0.6, 0.9] on type I, U[0.5, 0.8] on type II.
γ = 1; the goal is absorbing.

* ``kind="fixed"``: each of 4 robots follows a fixed route of 8 segments (the seed's city-block
  route, reduced to what matters: each segment's type and the robot's success), so each robot has
  one robot action (attempt / wait) and one human action (teleoperate / recover).
* ``kind="grid"``: a 5 x 5 grid; k robots move in the cardinal directions; every edge is type I
  or II with probability 1/2; each robot's start and goal are random and distinct.

The map is fixed by ``map_seed`` (a sweep over map seeds gives the seed's "random maps").
"""

from __future__ import annotations

import numpy as np

from hybridsa.beliefs.bernstein import BernsteinPoly
from hybridsa.models.multirobot import JointSAModel, RobotSA, joint_state
from hybridsa.types import Problem

ATTEMPT, FAIL, HELP = -2.0, -4.0, -0.75
TYPE_I, TYPE_II = 1, 2
# Human success ranges [lo, hi] (linear in θ_I for "P_I", in θ_II for "P_II" and "Q_II") and the
# robot's success range per edge type: the defaults of nav_fixed / nav_grid.
HUMAN = {"P_I": (0.5, 0.95), "P_II": (0.3, 0.8), "Q_II": (0.5, 0.9)}
ROBOT_RANGE = {TYPE_I: (0.6, 0.9), TYPE_II: (0.5, 0.8)}
_THETA_OF = {"P_I": 0, "P_II": 1, "Q_II": 1}
MOVES = ((-1, 0), (0, 1), (1, 0), (0, -1))  # N, E, S, W


def _checked_ranges(human: dict | None, robot: dict | None) -> tuple[dict, dict]:
    """Merge overrides into the default ranges and refuse ranges outside [0, 1] or reversed."""
    human = {**HUMAN, **{k: tuple(v) for k, v in (human or {}).items()}}
    robot = {**ROBOT_RANGE, **{int(k): tuple(v) for k, v in (robot or {}).items()}}
    unknown = set(human) - set(HUMAN) or set(robot) - set(ROBOT_RANGE)
    if unknown:
        raise ValueError(
            f"unknown navigation range key(s) {sorted(unknown)}: human keys are "
            f"{sorted(HUMAN)}, robot keys are edge types {sorted(ROBOT_RANGE)}"
        )
    for name, (lo, hi) in [*human.items(), *robot.items()]:
        if not 0.0 <= lo <= hi <= 1.0:
            raise ValueError(f"navigation success range {name!r} = [{lo}, {hi}] must satisfy 0 <= lo <= hi <= 1")
    return human, robot


def _human(name: str, human: dict | None = None) -> BernsteinPoly:
    """The human's success probability ``lo + (hi - lo) θ_i`` as a linear polynomial of θ."""
    lo, hi = (human or HUMAN)[name]
    slope = [0.0, 0.0]
    slope[_THETA_OF[name]] = hi - lo
    return BernsteinPoly.linear(lo, slope)


def graph_robot(num_nodes: int, goal: int, edges: dict, name: str = "robot", human: dict | None = None) -> RobotSA:
    """A robot on a directed graph of waypoints (one fail state per directed edge).

    Args:
        num_nodes: waypoints ``0..num_nodes-1``; ``goal`` is absorbing.
        edges: ``{(u, choice): (v, type, p_robot)}``: taking choice ``choice`` at u goes to v.
        human: the human's success ranges (default :data:`HUMAN`).

    Returns:
        the SA model: states ``0..num_nodes-1`` the waypoints, then one fail state per edge;
        ``num_auto = max choice + 1``; robot choice c attempts edge c, human choice c teleoperates
        it; in a fail state choice 0 is "wait" (robot) or "help" (human).
    """
    num_auto = 1 + max(c for _, c in edges)
    order = sorted(edges)
    fail = {e: num_nodes + k for k, e in enumerate(order)}
    S = num_nodes + len(order)
    rows, rewards, outcome = {}, {}, {}
    P = {TYPE_I: _human("P_I", human), TYPE_II: _human("P_II", human)}
    Q = _human("Q_II", human)
    for (u, c), (v, kind, p) in edges.items():
        if u == goal:
            continue
        f = fail[(u, c)]
        rows[(u, c)] = {v: p, f: 1.0 - p}
        rows[(u, c + num_auto)] = {v: P[kind], f: 1.0 - P[kind]}
        rewards[(u, c)], rewards[(u, c + num_auto)] = ATTEMPT, ATTEMPT + HELP
        outcome[(u, c, f)] = outcome[(u, c + num_auto, f)] = FAIL
        rows[(f, 0)] = {f: 1.0}  # the robot alone cannot leave a fail state
        rewards[(f, 0)] = ATTEMPT
        back = (v, P[kind]) if kind == TYPE_I else (u, Q)
        rows[(f, num_auto)] = {back[0]: back[1], f: 1.0 - back[1]}
        rewards[(f, num_auto)] = ATTEMPT + HELP
    return RobotSA(S, num_auto, rows, rewards, outcome, domain="box", dim=2, name=name)


def fixed_path_robot(
    rng: np.random.Generator,
    segments: int = 8,
    name: str = "robot",
    human: dict | None = None,
    robot: dict | None = None,
) -> RobotSA:
    """One robot's fixed route: ``segments`` segments of random type and robot success."""
    edges = {}
    for j in range(segments):
        kind = TYPE_I if rng.random() < 0.5 else TYPE_II
        lo, hi = (robot or ROBOT_RANGE)[kind]
        edges[(j, 0)] = (j + 1, kind, float(rng.uniform(lo, hi)))
    return graph_robot(segments + 1, segments, edges, name, human)


def grid_edges(rng: np.random.Generator, size: int = 5, robot: dict | None = None) -> dict:
    """Undirected grid edge types and robot successes: ``{(u, v) with u < v: (type, p_robot)}``."""
    out = {}
    for r in range(size):
        for c in range(size):
            u = r * size + c
            for dr, dc in ((0, 1), (1, 0)):
                if r + dr < size and c + dc < size:
                    kind = TYPE_I if rng.random() < 0.5 else TYPE_II
                    lo, hi = (robot or ROBOT_RANGE)[kind]
                    out[(u, (r + dr) * size + c + dc)] = (kind, float(rng.uniform(lo, hi)))
    return out


def grid_robot(edge_types: dict, goal: int, size: int = 5, name: str = "robot", human: dict | None = None) -> RobotSA:
    """A robot on the grid with goal ``goal`` (choices: N, E, S, W where on the grid)."""
    edges = {}
    for r in range(size):
        for c in range(size):
            u = r * size + c
            for k, (dr, dc) in enumerate(MOVES):
                rr, cc = r + dr, c + dc
                if 0 <= rr < size and 0 <= cc < size:
                    v = rr * size + cc
                    kind, p = edge_types[(min(u, v), max(u, v))]
                    edges[(u, k)] = (v, kind, p)
    return graph_robot(size * size, goal, edges, name, human)


def make_navigation_problem(
    kind: str = "fixed",
    num_robots: int = 4,
    map_seed: int = 0,
    segments: int = 8,
    size: int = 5,
    max_steps: int = 150,
    human: dict | None = None,
    robot: dict | None = None,
) -> Problem:
    """Hydra factory: the navigation Problem for one random map.

    Args:
        kind: ``"fixed"`` (routes of ``segments`` segments) or ``"grid"`` (``size`` x ``size``).
        num_robots: K.
        map_seed: seeds the map (segment types, robot successes, starts and goals).
        max_steps: episode cut-off (reaching it with robots short of their goals is a failure).
        human: overrides of the human's success ranges, e.g. ``{"Q_II": [0.1, 1.0]}`` (keys of
            :data:`HUMAN`; each probability is linear in its θ component between ``lo`` and ``hi``).
        robot: overrides of the robot's success range per edge type, e.g. ``{1: [0.3, 0.6]}``.

    Raises:
        ValueError: on an unknown range key or a range outside [0, 1].
    """
    human, robot = _checked_ranges(human, robot)
    rng = np.random.default_rng([map_seed, 7])
    if kind == "fixed":
        robots = [fixed_path_robot(rng, segments, f"robot{i + 1}", human, robot) for i in range(num_robots)]
        starts = [0] * num_robots
    elif kind == "grid":
        types = grid_edges(rng, size, robot)
        robots, starts = [], []
        for i in range(num_robots):
            start, goal = (int(v) for v in rng.choice(size * size, 2, replace=False))
            robots.append(grid_robot(types, goal, size, f"robot{i + 1}", human))
            starts.append(start)
    else:
        raise ValueError(f"navigation kind must be 'fixed' or 'grid', got {kind!r}")
    model = JointSAModel(robots)

    def sample_hidden(r: np.random.Generator):
        # θ = (θ_I, θ_II) ~ U[0, 1]^2, hidden.  The map seed is mixed in: the eval loop gives every
        # map the same episode seeds (0, 1, ...), so drawing θ from r alone would meet the same few
        # humans on every map (25 maps x 2 episodes were 2 humans).  Same (map, seed): same θ for
        # every planner, so comparisons stay paired.
        return [float(v) for v in np.random.default_rng([map_seed, 11, int(r.integers(2**62))]).random(2)]

    return Problem(
        f"nav_{kind}",
        model,
        model.exact_belief(),
        joint_state(robots, starts),
        sample_hidden,
        max_steps=max_steps,
        timeout_is_failure=True,
        finite_horizon=False,
        info={
            "kind": kind,
            "map_seed": map_seed,
            "num_robots": num_robots,
            "segments": segments,
            "size": size,
            "human": human,
            "robot": robot,
        },
    )
