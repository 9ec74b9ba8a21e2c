"""A leaf that knows θ: the optimal value ``V*_θ(s)`` of the simulation's own sampled MDP (BAMCP's natural leaf).

BAMCP samples one θ per simulation at the root (root sampling), so past the tree the simulation lives in a known MDP.
The best rollout there is the MDP's optimal policy, and its expected return is ``V*_θ(s)`` (over the problem's step
limit): this leaf returns it exactly, without a rollout's noise.  Solving the MDP per simulation would cost milliseconds, so the values are
solved once per model on a grid of θ (``points_per_axis`` per parameter of the box) and interpolated multilinearly
(:func:`grid_interpolate`; the kernel's twin is ``grid_value``, hybridsa/planners/search/compiled/evaluators.py).

It is the alternative to the θ-free leaves of :mod:`hybridsa.planners.search.value_leaf`, which give every simulation the
same prior-mean value and so cannot tell the search what learning θ is worth.
"""

from __future__ import annotations

import itertools

import numpy as np

from hybridsa.models.memo import per_model
from hybridsa.planners.make import mcts
from hybridsa.planners.search.mcts import MCTSSettings
from hybridsa.planners.search.plugins import LeafEvaluator
from hybridsa.planners.solvers.value_iteration import finite_horizon
from hybridsa.types import Problem


def grid_points(dim: int, points_per_axis: int) -> np.ndarray:
    """The grid's θ, shape (g^D, D), C order (the last parameter fastest), coordinates ``k / (g - 1)``."""
    axis = np.linspace(0.0, 1.0, points_per_axis)
    return np.array(list(itertools.product(axis, repeat=dim)), dtype=float).reshape(-1, dim)


def theta_grid_values(problem: Problem, points_per_axis: int = 9) -> np.ndarray:
    """``V*_θ(s)`` with the problem's ``max_steps`` to go at every grid θ, shape (S, g^D), read-only, memoised per model.

    Raises:
        ValueError: a model on the simplex (the grid is of the box), or fewer than 2 points per axis.
    """
    model = problem.model
    if getattr(model, "domain", "box") != "box":
        raise ValueError("the sampled-θ leaf grids the box [0, 1]^D; this model's θ lies on the simplex")
    if int(points_per_axis) < 2:
        raise ValueError(f"points_per_axis must be >= 2, got {points_per_axis}")

    H = int(problem.max_steps)

    def solve() -> np.ndarray:
        # The problem's step limit H, not the infinite-horizon V*: at a grid corner (θ = 0 or 1) some policies of a
        # shortest-path MDP never reach the goal, and value iteration does not converge there (Grid5-hard).
        pts = grid_points(model.dim, int(points_per_axis))
        V = np.stack([finite_horizon(model.mdp_at(t), H).V[H] for t in pts], axis=1)
        V.setflags(write=False)
        return V

    return per_model(model, ("theta_grid_values", int(points_per_axis), H), solve)


def grid_interpolate(values: np.ndarray, s: int, theta: np.ndarray) -> float:
    """``values[s]`` (g^D grid values) interpolated multilinearly at ``theta`` (D,), clipped to [0, 1]^D."""
    theta = np.clip(np.asarray(theta, dtype=float), 0.0, 1.0)
    D = len(theta)
    g = round(values.shape[1] ** (1.0 / D))
    t = theta * (g - 1)
    i0 = np.minimum(t.astype(int), g - 2)
    f = t - i0
    total = 0.0
    for bits in itertools.product((0, 1), repeat=D):
        b = np.array(bits)
        w = float(np.prod(np.where(b == 1, f, 1.0 - f)))
        idx = int(np.ravel_multi_index(tuple(i0 + b), (g,) * D))
        total += w * values[s, idx]
    return float(total)


class SampledThetaValue(LeafEvaluator):
    """The leaf ``V*_θ(s)`` of the simulation's θ (module docstring); ``grid_values`` from :func:`theta_grid_values`.

    The Python engine passes the sampled θ as the hidden part ``x`` of an HP²-MDP simulation.
    """

    def __init__(self, grid_values: np.ndarray):
        self.values = np.asarray(grid_values, dtype=float)

    def evaluate(self, s, x, depth_left, rng, belief=None) -> float:
        return 0.0 if depth_left <= 0 else grid_interpolate(self.values, s, x)

    def lower(self, lowered):
        """The kernel's THETA_VALUE leaf; None where the model's hidden part is not θ on the grid's dimension."""
        if not self.evaluates_as(SampledThetaValue):
            return None
        from hybridsa.planners.search.compiled.evaluators import theta_value_twin

        return theta_value_twin(self.values, lowered)


def mcts_theta_leaf(
    problem: Problem,
    seed: int,
    settings: MCTSSettings,
    backend: str = "auto",
    prior=None,
    evaluator=None,
    points_per_axis: int = 9,
):
    """The engine (``planners.factory.mcts``) with the sampled-θ leaf; the belief is the config's.

    ``evaluator`` exists only so that configs inheriting ``hp2.yaml`` can null its leaf.
    """
    if evaluator is not None:
        raise ValueError(f"mcts_theta_leaf builds its own leaf; got evaluator={evaluator!r} (set it to null)")
    leaf = SampledThetaValue(theta_grid_values(problem, points_per_axis))
    return mcts(problem, seed, settings, evaluator=leaf, prior=prior, backend=backend)
