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
``P_H^I = 0.5 + 0.45 θ_I``, ``P_H^II = 0.3 + 0.5 θ_II``, ``Q_H = 0.5 + 0.4 θ_II``.  The robot's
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
# Human success polynomials in θ = (θ_I, θ_II): (constant, slope, which θ).
HUMAN = {"P_I": (0.5, 0.45, 0), "P_II": (0.3, 0.5, 1), "Q_II": (0.5, 0.4, 1)}
ROBOT_RANGE = {TYPE_I: (0.6, 0.9), TYPE_II: (0.5, 0.8)}
MOVES = ((-1, 0), (0, 1), (1, 0), (0, -1))  # N, E, S, W


def _human(name: str) -> BernsteinPoly:
    c0, c1, i = HUMAN[name]
    slope = [0.0, 0.0]
    slope[i] = c1
    return BernsteinPoly.linear(c0, slope)


def graph_robot(num_nodes: int, goal: int, edges: dict, name: str = "robot") -> RobotSA:
    """A robot on a directed graph of waypoints (one fail state per directed edge).

    Args:
        num_nodes: waypoints ``0..num_nodes-1``; ``goal`` is absorbing.
        edges: ``{(u, choice): (v, type, p_robot)}``: taking choice ``choice`` at u goes to v.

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
    P = {TYPE_I: _human("P_I"), TYPE_II: _human("P_II")}
    Q = _human("Q_II")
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


def fixed_path_robot(rng: np.random.Generator, segments: int = 8, name: str = "robot") -> RobotSA:
    """One robot's fixed route: ``segments`` segments of random type and robot success."""
    edges = {}
    for j in range(segments):
        kind = TYPE_I if rng.random() < 0.5 else TYPE_II
        lo, hi = ROBOT_RANGE[kind]
        edges[(j, 0)] = (j + 1, kind, float(rng.uniform(lo, hi)))
    return graph_robot(segments + 1, segments, edges, name)


def grid_edges(rng: np.random.Generator, size: int = 5) -> dict:
    """Undirected grid edge types and robot successes: ``{(u, v) with u < v: (type, p_robot)}``."""
    out = {}
    for r in range(size):
        for c in range(size):
            u = r * size + c
            for dr, dc in ((0, 1), (1, 0)):
                if r + dr < size and c + dc < size:
                    kind = TYPE_I if rng.random() < 0.5 else TYPE_II
                    lo, hi = ROBOT_RANGE[kind]
                    out[(u, (r + dr) * size + c + dc)] = (kind, float(rng.uniform(lo, hi)))
    return out


def grid_robot(edge_types: dict, goal: int, size: int = 5, name: str = "robot") -> RobotSA:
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
    return graph_robot(size * size, goal, edges, name)


def make_navigation_problem(kind: str = "fixed", num_robots: int = 4, map_seed: int = 0, segments: int = 8,
                            size: int = 5, max_steps: int = 150) -> Problem:
    """Hydra factory: the navigation Problem for one random map.

    Args:
        kind: ``"fixed"`` (routes of ``segments`` segments) or ``"grid"`` (``size`` x ``size``).
        num_robots: K.
        map_seed: seeds the map (segment types, robot successes, starts and goals).
        max_steps: episode cut-off (reaching it with robots short of their goals is a failure).
    """
    rng = np.random.default_rng([map_seed, 7])
    if kind == "fixed":
        robots = [fixed_path_robot(rng, segments, f"robot{i + 1}") for i in range(num_robots)]
        starts = [0] * num_robots
    elif kind == "grid":
        types = grid_edges(rng, size)
        robots, starts = [], []
        for i in range(num_robots):
            start, goal = (int(v) for v in rng.choice(size * size, 2, replace=False))
            robots.append(grid_robot(types, goal, size, f"robot{i + 1}"))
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

    return Problem(f"nav_{kind}", model, model.exact_belief(), joint_state(robots, starts), sample_hidden,
                   max_steps=max_steps, timeout_is_failure=True, finite_horizon=False,
                   info={"kind": kind, "map_seed": map_seed, "num_robots": num_robots})
