"""Clairvoyant and θ-blind references for a drifting hidden θ (the Ch.6 cont-MOMDP): what inferring θ is worth.

hybridsa/planners/baselines/theta_baselines.py brackets learners of a *static* θ with exact policies.  With a
drifting θ (seed Ch.6: the human tires with use) there is no exact policy to compute, so both
references are the same search as the planner under test, given another root belief:

* **clairvoyant**: the root belief is a point at the world's *current* true θ (told through the
  ``observe_truth`` hook that ``run_episode`` calls after every real step).  The search still
  simulates the future drift, so it is the best a planner can do without foreseeing the noise; a
  learner of θ can come close to it, not beat it in expectation (up to the search's own error).
* **θ-blind**: the root belief is the prior pushed through the drift of the actions taken so far,
  never weighted by what happened: it knows how the human tires on average, and learns nothing
  from the photos.  ``clairvoyant − θ-blind`` bounds what any belief over θ can add in the domain.

Both wrap a planner factory's planner (``inner``), so the budget, the engine and the settings are
those of the planner compared.
"""

from __future__ import annotations

import numpy as np

from hybridsa.planners.make import mcts
from hybridsa.types import Budget

MODES = ("clairvoyant", "blind")


class DriftReferencePlanner:
    """Plans with ``inner`` from a reference root belief (module docstring).

    Args:
        inner: a planner (``plan(s, belief, budget, steps_left)``, ``advance``, ``reset``).
        model: the cont-MOMDP (``particle_belief``, ``drift_batch``, ``theta0``).
        mode: "clairvoyant" or "blind".
        num_particles: particles of the blind belief (the clairvoyant one is a point: 1 would do,
            but the same count keeps the root sampling alike).
        seed: the blind belief's drift noise and the filters' seeds.
    """

    def __init__(self, inner, model, mode: str, num_particles: int = 200, seed: int = 0):
        if mode not in MODES:
            raise ValueError(f"mode must be one of {MODES}, got {mode!r}")
        if num_particles < 1:
            raise ValueError(f"num_particles must be >= 1, got {num_particles}")
        self.inner, self.model, self.mode, self.num_particles = inner, model, mode, int(num_particles)
        self.seed = int(seed)
        self.reset()

    def reset(self) -> None:
        self.inner.reset()
        self._rng = np.random.default_rng([self.seed, 1])
        self._truth = None
        self._blind = np.tile(np.asarray(self.model.theta0, dtype=float), (self.num_particles, 1))
        self._last = None  # (s, a) of the last decision, for the blind drift

    def observe_truth(self, x) -> None:
        """Engine hook (run_episode): the world's true hidden θ, shape (K,), at the start and after every step."""
        self._truth = np.asarray(x, dtype=float)

    def _root_belief(self):
        if self.mode == "clairvoyant":
            if self._truth is None:
                raise ValueError(
                    "the clairvoyant reference needs the true θ: run it through run_episode "
                    "(which calls observe_truth), or call observe_truth(x) before plan"
                )
            theta = self._truth
        else:
            theta = self._blind
        return self.model.particle_belief(self.num_particles, seed=int(self._rng.integers(2**31)), theta0=theta)

    def plan(self, s, belief, budget: Budget | float, steps_left: int | None = None):
        """Search from ``s``; the given ``belief`` (the real one) is ignored for the reference's own."""
        res = self.inner.plan(s, self._root_belief(), budget, steps_left=steps_left)
        self._last = (s, res.action)
        return res

    def advance(self, a: int, o) -> None:
        if self._last is not None:
            s, act = self._last
            self._blind = self.model.drift_batch(self._blind, s, act, self._rng)
        self.inner.advance(a, o)


def drift_reference(
    problem, seed: int, settings, mode: str, num_particles: int = 200, backend: str = "auto", evaluator=None
):
    """Planner factory (conf/planner/drift_clairvoyant.yaml, ``mode`` clairvoyant or blind): pure search
    (:func:`~hybridsa.planners.make.mcts`) from the clairvoyant or θ-blind root belief."""
    if not hasattr(problem.model, "drift_batch"):
        raise ValueError(
            f"drift references need a model with a drifting θ (drift_batch); {problem.name!r}'s "
            f"{type(problem.model).__name__} has none"
        )
    inner = mcts(problem, seed, settings, evaluator=evaluator, backend=backend)
    return DriftReferencePlanner(inner, problem.model, mode, num_particles, seed)
