"""The Tiger problem (seed Ch.2; Cassandra et al.): the reference POMDP.

Hidden state: the tiger is behind the left (0) or right (1) door.
Actions: 0 listen (-1), 1 open-left, 2 open-right (+10 for the treasure, -100 for the tiger).
Observations: 0 hear-left, 1 hear-right (correct with probability ``accuracy``), 2 door-opened.

Two variants:
* ``"reset"`` (the classic continuing problem, as in pomdp_py): opening a door resets the tiger
  uniformly and yields an uninformative hear-left/right observation (probability 1/2 each).
* ``"episodic"``: opening a door ends the episode (observable state 1 is absorbing).
"""

from __future__ import annotations

import numpy as np

from hybridsa.beliefs.categorical import CategoricalBelief
from hybridsa.models.pomdp import TabularPOMDP
from hybridsa.types import Problem

LISTEN, OPEN_LEFT, OPEN_RIGHT = 0, 1, 2
HEAR_LEFT, HEAR_RIGHT, OPENED = 0, 1, 2
ACTION_NAMES = ("listen", "open-left", "open-right")


def make_tiger(
    variant: str = "reset",
    accuracy: float = 0.85,
    discount: float = 0.95,
    listen_cost: float = 1.0,
    tiger_penalty: float = 100.0,
    treasure: float = 10.0,
) -> TabularPOMDP:
    """Build the Tiger POMDP.

    Args:
        variant: "reset" (continuing) or "episodic" (opening ends the episode).
        accuracy: probability of hearing the tiger on its side when listening.
        discount: gamma.

    Returns:
        a TabularPOMDP with S = 1 ("reset") or 2 ("episodic"), X = 2, A = 3, Z = 3.
    """
    if variant not in ("reset", "episodic"):
        raise ValueError(f"Tiger variant must be 'reset' or 'episodic', got {variant!r}")
    S = 1 if variant == "reset" else 2
    X, A, Z = 2, 3, 3
    T = np.zeros((S, X, A, S, X))
    R = np.zeros((S, X, A))
    O = np.zeros((A, S, X, Z))
    for x in range(X):
        T[0, x, LISTEN, 0, x] = 1.0
        R[0, x, LISTEN] = -listen_cost
        for a, door in ((OPEN_LEFT, 0), (OPEN_RIGHT, 1)):
            R[0, x, a] = -tiger_penalty if x == door else treasure
            if variant == "reset":
                T[0, x, a, 0, :] = 0.5
            else:
                T[0, x, a, 1, x] = 1.0
    if variant == "episodic":
        T[1, :, :, 1, :] = np.eye(X)[:, None, :]  # absorbing, never acted in
    for s2 in range(S):
        for x2 in range(X):
            O[LISTEN, s2, x2, x2] = accuracy
            O[LISTEN, s2, x2, 1 - x2] = 1.0 - accuracy
            for a in (OPEN_LEFT, OPEN_RIGHT):
                if variant == "reset":
                    O[a, s2, x2, :2] = 0.5
                else:
                    O[a, s2, x2, OPENED] = 1.0
    if variant == "episodic":
        O[LISTEN, 1] = 0.0
        O[LISTEN, 1, :, OPENED] = 1.0
    terminal = np.array([False] * S) if variant == "reset" else np.array([False, True])
    names = {
        "actions": list(ACTION_NAMES),
        "hidden": ["tiger-left", "tiger-right"],
        "observations": ["hear-left", "hear-right", "door-opened"],
    }
    return TabularPOMDP(T, R, O, discount=discount, terminal=terminal, names=names)


def tiger_prior(model: TabularPOMDP) -> CategoricalBelief:
    """The uniform initial belief over the tiger's door, bound to ``model``."""
    return CategoricalBelief.uniform(2, model)


class ListenTwicePolicy:
    """Hand-written baseline: listen until two more hear-X than hear-other, then open the other door.

    It acts on the exact belief: with accuracy p the posterior after a net count of k is
    p^k / (p^k + (1-p)^k), so "net two" is a belief threshold.
    """

    def __init__(self, model: TabularPOMDP, net: int = 2):
        p = model.O[LISTEN, 0, 0, 0]
        self.threshold = p**net / (p**net + (1 - p) ** net) - 1e-9

    def act(self, s, belief: CategoricalBelief, rng=None) -> int:
        left = belief.probs[0]
        if left >= self.threshold:
            return OPEN_RIGHT
        if 1.0 - left >= self.threshold:
            return OPEN_LEFT
        return LISTEN


def make_tiger_problem(
    variant: str = "reset", accuracy: float = 0.85, discount: float = 0.95, max_steps: int = 10
) -> Problem:
    """Tiger as an episode: uniform prior, tiger placed uniformly, ``max_steps`` real steps.

    The continuing ("reset") variant has no failure; the episodic one ends when a door opens.
    ``info`` records the parameters (accuracy, discount, rewards), so that a net trained on one
    Tiger is refused for another (``problem_info`` of the checkpoint's meta, learn/guided.py).  The
    horizon is not repeated there: it is ``max_steps``, which checkpoints record and compare apart.
    """
    model = make_tiger(variant, accuracy, discount)
    return Problem(
        name=f"tiger-{variant}",
        model=model,
        prior=tiger_prior(model),
        initial_state=0,
        sample_hidden=lambda rng: int(rng.integers(2)),
        max_steps=max_steps,
        timeout_is_failure=False,
        finite_horizon=True,
        info=tiger_info(model, variant, accuracy),
    )


def tiger_info(model: TabularPOMDP, variant: str, accuracy: float) -> dict:
    """The parameters of a Tiger model as scalars; the rewards are read back from ``model.R``, so they
    are the model's whatever defaults :func:`make_tiger` had."""
    return {
        "variant": variant,
        "accuracy": float(accuracy),
        "discount": float(model.discount),
        "listen_cost": float(-model.R[0, 0, LISTEN]),
        "tiger_penalty": float(-model.R[0, 0, OPEN_LEFT]),
        "treasure": float(model.R[0, 0, OPEN_RIGHT]),
    }
