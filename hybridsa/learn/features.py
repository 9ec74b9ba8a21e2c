"""Belief features: (observable state, belief, steps to go) -> one fixed-length float vector.

The same encoder serves the real belief of an episode and the lazily computed beliefs at tree
nodes, so a network trained on one sees the other in the same coordinates.  It dispatches on the
belief type (each belief already knows its own fixed-length summary, ``belief.features(spec)``):

* :class:`~hybridsa.beliefs.CategoricalBelief`: the probabilities, or (``FeatureSpec.categorical = "summary"``) the
  model's linear summary of them, ``probs @ M`` with ``M = model.hidden_summary()`` of shape (X, F): RockSample's
  is each rock's probability of being good and unsampled, 15 numbers where the probabilities are 32,768;
* :class:`~hybridsa.beliefs.PolynomialBelief`: normalised Bernstein weights at a fixed degree
  (reduced or elevated) plus mean and variance;
* particle beliefs: weighted mean, std and quantiles per dimension, plus the effective sample size
  as a fraction (how much to trust the rest);
* :class:`~hybridsa.beliefs.DirichletCounts` / :class:`~hybridsa.beliefs.BAMOMDPBelief`:
  normalised counts (means) and log totals.

The observable state is encoded by ``model.state_features(s)`` when the model offers it, else
one-hot over ``model.num_states`` for integer states, else the state's numbers as given.  Steps
to go enter as a scaled scalar plus a one-hot capped at ``max_togo`` (finite-horizon values
change shape with the horizon, e.g. Tiger's last step never opens a door).
"""

from __future__ import annotations

from collections.abc import Hashable
from dataclasses import dataclass, field

import numpy as np

from hybridsa.beliefs import BAMOMDPBelief, DirichletCounts, PolynomialBelief
from hybridsa.beliefs.categorical import CategoricalBelief
from hybridsa.beliefs.particles import ParticleBelief


@dataclass
class FeatureSpec:
    """How beliefs become vectors (mirrored by ``features:`` in conf/train.yaml).

    Attributes:
        max_togo: steps-to-go one-hot cap (larger values share the last slot). None (the training
            config's default): the trainer sets it to the problem's horizon, or the search depth
            for continuing problems, and stores the resolved value in the checkpoint.
        poly_degree: Bernstein degree of polynomial features (None: the belief's default).
        quantiles: quantile levels of particle features.
        categorical: a categorical belief's features: "probs" (its X probabilities) or "summary" (the model's
            linear summary ``probs @ model.hidden_summary()``, F numbers; for hidden spaces too large to feed a net).
    """

    max_togo: int | None = 16
    poly_degree: int | None = None
    quantiles: list = field(default_factory=lambda: [0.1, 0.5, 0.9])
    categorical: str = "probs"

    def __post_init__(self):
        if self.max_togo is not None and self.max_togo < 1:
            raise ValueError(f"FeatureSpec.max_togo must be >= 1, got {self.max_togo}")
        self.quantiles = [float(q) for q in self.quantiles]
        if any(not 0.0 <= q <= 1.0 for q in self.quantiles):
            raise ValueError(f"FeatureSpec.quantiles must lie in [0, 1], got {self.quantiles}")
        if self.categorical not in CATEGORICAL_FEATURES:
            raise ValueError(f"FeatureSpec.categorical must be one of {CATEGORICAL_FEATURES}, got {self.categorical!r}")


CATEGORICAL_FEATURES = ("probs", "summary")


def hidden_summary(model, prior) -> np.ndarray:
    """The (X, F) float64 matrix of ``FeatureSpec.categorical = "summary"``: ``model.hidden_summary()``.

    Raises:
        TypeError: the prior is not a CategoricalBelief, or the model has no ``hidden_summary``, naming which.
        ValueError: the matrix's shape is not (X, F) for the prior's X hidden values.
    """
    if not isinstance(prior, CategoricalBelief):
        raise TypeError(
            f'features.categorical="summary" needs a CategoricalBelief, the prior is a {type(prior).__name__}'
        )
    fn = getattr(model, "hidden_summary", None)
    if fn is None:
        raise TypeError(
            f'features.categorical="summary": {type(model).__name__} has no hidden_summary() (an (X, F) matrix); '
            "use features.categorical=probs"
        )
    M = np.asarray(fn(), dtype=np.float64)
    if M.ndim != 2 or M.shape[0] != len(prior.probs):
        raise ValueError(
            f"{type(model).__name__}.hidden_summary() has shape {M.shape}, expected ({len(prior.probs)}, F)"
        )
    return M


def belief_features(belief, spec: FeatureSpec) -> np.ndarray:
    """The belief part of the feature vector, shape (B,) float64 (B fixed per belief type and model).

    Raises:
        TypeError: for a belief type with no ``features`` method, naming the type.
    """
    if isinstance(belief, CategoricalBelief):
        return np.asarray(belief.probs, dtype=float)
    if isinstance(belief, PolynomialBelief):
        return np.asarray(belief.features({"degree": spec.poly_degree} if spec.poly_degree else None), dtype=float)
    if isinstance(belief, ParticleBelief):
        return belief.features(spec.quantiles, ess=True)  # [statistics (float32 values), ess / M]
    if isinstance(belief, DirichletCounts | BAMOMDPBelief):
        return np.asarray(belief.features(), dtype=float)
    fn = getattr(belief, "features", None)
    if fn is None:
        raise TypeError(f"cannot make features of a {type(belief).__name__}: it has no features(spec) method")
    return np.asarray(fn(), dtype=float).ravel()


class FeatureEncoder:
    """Encodes ``(s, belief, togo)`` as ``[state (S_f), belief (B), togo scalar (1), togo one-hot (K+1)]``.

    Args:
        model: the planning model (gives ``state_features`` or ``num_states``).
        prior: a belief of the type the encoder will see (fixes the belief width B).
        spec: a :class:`FeatureSpec`.

    Attributes:
        size: D, the vector length.
        belief_type: the name of the prior's type (checkpoints record it).
    """

    def __init__(self, model, prior, spec: FeatureSpec | None = None, initial_state: Hashable = 0):
        self.model, self.spec = model, spec or FeatureSpec()
        if self.spec.max_togo is None:
            raise ValueError("FeatureSpec.max_togo is None: resolve it to the horizon first (the trainer does)")
        self._state_fn = getattr(model, "state_features", None)
        self._num_states = getattr(model, "num_states", None)
        self._onehot = self._state_fn is None and isinstance(self._num_states, int)
        # (X, F) or None: a categorical belief's features are probs @ summary (FeatureSpec.categorical)
        self.summary = hidden_summary(model, prior) if self.spec.categorical == "summary" else None
        self.state_size = len(self.state_part(initial_state))
        self.belief_size = len(belief_features(prior, self.spec)) if self.summary is None else self.summary.shape[1]
        self.belief_type = type(prior).__name__
        self.size = self.state_size + self.belief_size + 2 + self.spec.max_togo
        self._togo = np.eye(self.spec.max_togo + 1)

    def state_part(self, s: Hashable) -> np.ndarray:
        """The observable state's features, shape (S_f,)."""
        if self._state_fn is not None:
            return np.asarray(self._state_fn(s), dtype=float).ravel()
        if self._onehot and isinstance(s, int | np.integer):
            if not 0 <= s < self._num_states:
                raise ValueError(f"state {s} outside 0..{self._num_states - 1}")
            v = np.zeros(self._num_states)
            v[s] = 1.0
            return v
        return np.asarray(s, dtype=float).ravel()

    def belief_part(self, belief) -> np.ndarray:
        """The belief's features, shape (B,).

        Raises:
            ValueError: when the belief's features have another width than the prior's (the
                belief type or the model changed), naming both widths.
        """
        b = belief_features(belief, self.spec)
        if self.summary is not None and isinstance(belief, CategoricalBelief) and len(b) == len(self.summary):
            b = b @ self.summary
        if len(b) != self.belief_size:
            raise ValueError(
                f"{type(belief).__name__} features have width {len(b)}, the encoder was built "
                f"for {self.belief_type} of width {self.belief_size}"
            )
        return b

    def __call__(self, s: Hashable, belief, togo: int) -> np.ndarray:
        """Shape (D,) float64 (raises as :meth:`belief_part`)."""
        b = self.belief_part(belief)
        k = min(max(int(togo), 0), self.spec.max_togo)
        return np.concatenate([self.state_part(s), b, [k / self.spec.max_togo], self._togo[k]])

    def batch(self, items) -> np.ndarray:
        """Stack ``[(s, belief, togo), ...]`` into shape (N, D) float32."""
        return (
            np.stack([self(s, b, t) for s, b, t in items]).astype(np.float32)
            if items
            else np.zeros((0, self.size), dtype=np.float32)
        )
