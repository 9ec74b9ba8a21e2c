"""θ-free value leaves for BAMCP on HP²-MDPs (issue #17): one table ``V (S,)`` for every belief.

On the SeaGrid strait the goal-distance leaf (``goal_distance.py``) is blind to the currents: it
counts steps of the support graph, where a jet the glider cannot stem is one step like any other,
so the search takes the strait for the short way home and times out against it (see
``benchmarks/probes/ch5_strait_leaf_probe.py``).  The tables here know the currents *on average over the
prior* and nothing about the true θ, so every belief (exact, weighted particles, particle filter)
gets the same leaf and a comparison stays about beliefs.  Each is a ``ValueTable`` (it lowers to
the compiled kernel) and is memoised per model.

``leaf`` kinds:

* ``prior_mean``      -- V* of the MDP at the prior-mean θ (value iteration);
* ``blind_policy``    -- the value of the best θ-blind stationary policy (``theta_baselines.best_blind``),
  averaged over ``num_draws`` prior draws, over the problem's step limit: what a θ-free policy can
  surely get from each state (a pessimistic leaf, like a good default rollout evaluated exactly);
* ``mean_clairvoyant`` -- ``E_θ[V*_θ(s)]`` over the same draws (optimistic: full information).
"""

from __future__ import annotations

import numpy as np

from hybridsa.models.memo import per_model
from hybridsa.planners.make import mcts
from hybridsa.planners.search.evaluators import ValueTable
from hybridsa.planners.search.mcts import MCTSSettings
from hybridsa.planners.solvers.value_iteration import finite_horizon, value_iteration
from hybridsa.types import Problem

LEAVES = ("prior_mean", "blind_policy", "mean_clairvoyant")


def _draws(problem: Problem, num_draws: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.array([problem.sample_hidden(rng) for _ in range(int(num_draws))], dtype=float)


def theta_free_values(problem: Problem, leaf: str = "prior_mean", num_draws: int = 64, seed: int = 0) -> np.ndarray:
    """The leaf table ``V (S,)`` of kind ``leaf`` (module docstring), read-only and memoised per model.

    Args:
        problem: an HP²-MDP problem (its model has ``mdp_at(θ)``).
        num_draws, seed: the prior draws of ``blind_policy`` / ``mean_clairvoyant`` (seeded: the same
            table in every episode and for every belief).

    Raises:
        ValueError: unknown ``leaf``.  TypeError: a model without ``mdp_at``.
    """
    if leaf not in LEAVES:
        raise ValueError(f"leaf must be one of {LEAVES}, got {leaf!r}")
    model = problem.model
    if not hasattr(model, "mdp_at"):
        raise TypeError(f"a θ-free value leaf needs an HP²-MDP with mdp_at(θ), got {type(model).__name__}")
    mean = np.asarray(problem.prior.mean(), dtype=float)
    H = int(problem.max_steps)

    def solve() -> np.ndarray:
        if leaf == "prior_mean":
            V = value_iteration(model.mdp_at(mean)).V
        elif leaf == "mean_clairvoyant":
            # finite_horizon(...).V is (H+1, S), V[t] with t steps to go.
            V = np.mean([finite_horizon(model.mdp_at(t), H).V[H] for t in _draws(problem, num_draws, seed)], axis=0)
        else:
            from hybridsa.planners.baselines.theta_baselines import blind_policy_values

            V = blind_policy_values(problem, num_draws, seed)
        V = np.asarray(V, dtype=float)
        V.setflags(write=False)
        return V

    return per_model(model, ("theta_free_values", leaf, int(num_draws), int(seed), mean.tobytes(), H), solve)


def mcts_value_leaf(
    problem: Problem,
    seed: int,
    settings: MCTSSettings,
    backend: str = "auto",
    prior=None,
    evaluator=None,
    leaf: str = "prior_mean",
    num_draws: int = 64,
    leaf_seed: int = 0,
):
    """The engine (``planners.factory.mcts``) with a θ-free value leaf; the belief is the config's.

    ``evaluator`` exists only so that configs inheriting ``hp2.yaml`` can null its leaf; any other
    value is refused (this factory's leaf is the point of it).
    """
    if evaluator is not None:
        raise ValueError(f"mcts_value_leaf builds its own leaf; got evaluator={evaluator!r} (set it to null)")
    V = theta_free_values(problem, leaf, num_draws, leaf_seed)
    return mcts(problem, seed, settings, evaluator=ValueTable(V), prior=prior, backend=backend)
