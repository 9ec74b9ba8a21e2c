"""Models lowered to flat arrays, for the compiled search (hybridsa/planners/search/compiled/).

A model family lowers itself once, at construction of a compiled planner, by a ``lower()``
method returning a :class:`LoweredModel`.  Every family shares one format, so one kernel runs
them all and never imports a domain:

* the *hidden part* of a simulation is a pair ``(x, θ)``: a discrete hidden index ``x`` (the
  profile state of a SO-SAS, the tiger's door, a BA-MOMDP's level θ̃; dynamic, it moves with
  each outcome) and a continuous static parameter vector ``θ`` of length ``D`` (an HP²-MDP's θ,
  a BA-MOMDP's root-sampled level dynamics λ; ``D = 0`` elsewhere);
* a *row* is one ``(s, x, a)``, flat index ``(s * X + x) * A + a`` (or, with *bit rows* below, one ``(s, a)`` and
  the bit of ``x`` it reads).  Its outcomes
  ``k in [row_start[r], row_start[r + 1])`` each carry a full step result
  ``(s', x', o, reward, done)`` — the outcome order is the Python model's own order;
* an outcome's probability is a polynomial in θ written as a sum of monomials.  A row whose
  polynomials are all constants (every tabular row; an HP²-MDP row that does not depend on θ)
  stores cumulative probabilities instead, so sampling it is one uniform draw and a short scan.

Shapes (S states, X hidden indices, A actions, R = S*X*A rows, K outcomes, T monomial terms,
F monomial factors, D = len(θ)):

==================  ==========  ========  ===================================================
field               shape       dtype     meaning
==================  ==========  ========  ===================================================
legal               (S, A)      int64     legal actions of s, padded; first legal_count[s] used
legal_count         (S,)        int64     number of legal actions of s (>= 1)
terminal            (S,)        bool      absorbing observable states
row_start           (R + 1,)    int64     outcome range of each row (empty: no such row)
row_const           (R,)        bool      the row's probabilities do not depend on θ
out_s2/x2/o         (K,)        int64     next state, next hidden index, observation id
out_reward          (K,)        float64   reward of the step (a cost is negative)
out_done            (K,)        bool      the next state is terminal
out_cum             (K,)        float64   cumulative probability within a constant row
out_term_start      (K + 1,)    int64     monomial terms of each outcome's polynomial
term_coef           (T,)        float64   coefficient of each term
term_fac_start      (T + 1,)    int64     factors of each term
fac_var / fac_pow   (F,)        int64     θ index and power of each factor
drift_act           (A,)|(0,)   bool      actions after which θ drifts (empty: θ is static)
drift_mu            (S, A, D)   float64   drift mean of θ after (s, a) (empty (0, 0, 0): static)
drift_noise         ()          float64   drift noise scale (hybridsa/planners/search/compiled/hidden.py)
level_group         (A,)|(0,)   int64     θ-row group of each action's level draw, -1: none (empty: none)
row_base            (S·A,)|(0,) int64     bit rows: the first row of (s, a) (empty: rows are (s, x, a))
row_bit             (S·A,)|(0,) int64     bit rows: the bit of x the rows of (s, a) read, -1: none (one row)
out_x_and           (K,)|(0,)   int64     bit rows: x' = (x & out_x_and[k]) | out_x2[k]
==================  ==========  ========  ===================================================

*Bit rows* (optional; RockSample(15, 15)): when the hidden index is a bit vector (``X = 2^b``) and each ``(s, a)``
reads at most one bit of it (a rock's quality: sampling or checking one rock), the rows are kept per ``(s, a, bit)``
instead of per ``(s, x, a)``: row ``row_base[s·A + a] + ((x >> row_bit[s·A + a]) & 1)`` (``row_bit = -1``: the one
row ``row_base[s·A + a]``), and an outcome's next hidden index is ``(x & out_x_and[k]) | out_x2[k]`` (a sample clears
the rock's bit: ``out_x_and = ~(1 << i)``, ``out_x2 = 0``).  The row table then has ``R = len(row_start) - 1`` rows,
twice ``S·A`` at most, instead of ``S·X·A``: RockSample(15, 15) has 7,910 rows instead of 148 M.  Why: a model whose
outcomes read one bit of a 2^15-valued index would otherwise store every row 2^14 times over.

A *drifting* θ (the cont-MOMDP, family "contmomdp") is a point on the simplex that moves after
every action with ``drift_act[a]``: the step samples the outcome at the current θ, then θ moves by
``drift_mu[s, a]`` plus Gaussian noise, clipped and renormalised, as ``ContMOMDP.drift`` does.
Elsewhere ``drift_act`` is empty and θ stays the root sample for the whole simulation.

A *level drawn from θ* (the BA-MOMDP, family "bamomdp"): after a step of an action with
``level_group[a] = g >= 0`` the hidden index moves to ``x' ~ θ[(g·X + x)·X : (g·X + x + 1)·X]``, a
row of the root-sampled level dynamics, instead of the outcome's ``x'``.  The rows themselves stay
constant, so sampling ``s'`` is a cumulative scan as for a tabular model.

Observations are integer ids in ``[0, Z)``: the Python model's own ``o`` (``s'`` for a MOMDP or
an HP²-MDP, the observation index of a TabularPOMDP with an O model), so a compiled tree and a
Python tree key the same histories.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from hybridsa.types import ModelError

#: How root samples of a belief map to ``(x, θ)``: "categorical" (ints in [0, X)), "theta"
#: (float vectors of length D), "ignored" (a tabular MDP carries x unchanged and never reads it) or
#: "custom" (the model's own ``encoder``, e.g. the BA-MOMDP's ``(θ̃ index, λ)`` samples).
HIDDEN_KINDS = ("categorical", "theta", "ignored", "custom")


class ModelArrays(NamedTuple):
    """What the compiled search reads of a :class:`LoweredModel` (the module docstring gives each field's shape).

    A NamedTuple so that numba passes it as one typed argument and the kernel reads fields by name
    (``m.row_start``); ``X`` and ``A`` are the numbers of hidden indices and actions.
    """

    X: int
    A: int
    legal: np.ndarray
    legal_count: np.ndarray
    row_start: np.ndarray
    row_const: np.ndarray
    out_s2: np.ndarray
    out_x2: np.ndarray
    out_o: np.ndarray
    out_reward: np.ndarray
    out_done: np.ndarray
    out_cum: np.ndarray
    out_term_start: np.ndarray
    term_coef: np.ndarray
    term_fac_start: np.ndarray
    fac_var: np.ndarray
    fac_pow: np.ndarray
    drift_act: np.ndarray
    drift_mu: np.ndarray
    drift_noise: float
    level_group: np.ndarray
    # bit rows (module docstring); None for rows per (s, x, a), so that numba compiles the kernel for that layout
    # without the bit-row branch (a None argument's code is dropped, as for the kernel's optional plug-ins)
    row_base: np.ndarray | None
    row_bit: np.ndarray | None
    out_x_and: np.ndarray | None


@dataclass(frozen=True)
class LoweredModel:
    """A model as arrays (see the module docstring for every field's shape)."""

    family: str
    hidden: str
    num_states: int
    num_hidden: int
    num_actions: int
    num_observations: int
    theta_dim: int
    discount: float
    legal: np.ndarray
    legal_count: np.ndarray
    terminal: np.ndarray
    row_start: np.ndarray
    row_const: np.ndarray
    out_s2: np.ndarray
    out_x2: np.ndarray
    out_o: np.ndarray
    out_reward: np.ndarray
    out_done: np.ndarray
    out_cum: np.ndarray
    out_term_start: np.ndarray
    term_coef: np.ndarray
    term_fac_start: np.ndarray
    fac_var: np.ndarray
    fac_pow: np.ndarray
    encoder: Callable | None = None  # hidden == "custom": samples -> (x (n,) int, θ (n, D) float)
    drift_act: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=bool))
    drift_mu: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 0)))
    drift_noise: float = 0.0
    level_group: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    # hidden == "custom", optional: belief.sample_arrays(rng, n) -> (x (n,) int, θ (n, D) float), used
    # by sample_root when the belief has sample_arrays (no Python object per sample).
    array_encoder: Callable | None = None
    #: Hashable model states (and observations, which are next states) -> ids in [0, S), for models
    #: whose states are not ints (the joint model's tuples); None: states are their own ids.
    state_encoder: Callable | None = None
    #: The inverse of ``state_encoder``: id -> model state (features of a state need the state itself).
    state_decoder: Callable | None = None
    #: Bit rows (module docstring): (S·A,) first row and read bit of each (s, a), (K,) AND masks of x'; empty:
    #: rows are (s, x, a).
    row_base: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    row_bit: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    out_x_and: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))

    def __post_init__(self):
        if self.hidden not in HIDDEN_KINDS:
            raise ModelError(f"hidden kind must be one of {HIDDEN_KINDS}, got {self.hidden!r}")
        if (self.hidden == "custom") != (self.encoder is not None):
            raise ModelError("a LoweredModel has an encoder exactly when its hidden kind is 'custom'")
        S, X, A = self.num_states, self.num_hidden, self.num_actions
        K = len(self.out_s2)
        R = len(self.row_start) - 1 if self.bit_rows else S * X * A
        if self.bit_rows:
            self._check_bit_rows(R, K)
        expect = {
            "legal": (S, A),
            "legal_count": (S,),
            "terminal": (S,),
            "row_start": (R + 1,),
            "row_const": (R,),
            "out_x2": (K,),
            "out_o": (K,),
            "out_reward": (K,),
            "out_done": (K,),
            "out_cum": (K,),
            "out_term_start": (K + 1,),
            "term_fac_start": (len(self.term_coef) + 1,),
            "fac_pow": (len(self.fac_var),),
        }
        for name, shape in expect.items():
            got = getattr(self, name).shape
            if got != shape:
                raise ModelError(f"LoweredModel.{name} must have shape {shape}, got {got}")
        if np.any(self.legal_count < 1) or np.any(self.legal_count > A):
            raise ModelError("LoweredModel.legal_count must lie in [1, A] for every state")
        if len(self.drift_act):
            if self.hidden != "theta" or self.theta_dim < 1:
                raise ModelError("a drifting θ needs hidden kind 'theta' and theta_dim >= 1")
            if self.drift_act.shape != (A,) or self.drift_mu.shape != (S, A, self.theta_dim):
                raise ModelError(
                    f"LoweredModel.drift_act / drift_mu must have shapes ({A},) and "
                    f"({S}, {A}, {self.theta_dim}), got {self.drift_act.shape} and {self.drift_mu.shape}"
                )
            if not (self.drift_noise >= 0.0 and np.isfinite(self.drift_noise)):
                raise ModelError(f"LoweredModel.drift_noise must be finite and >= 0, got {self.drift_noise}")
        elif self.drift_mu.size:
            raise ModelError("LoweredModel.drift_mu is given but drift_act is empty")
        if len(self.level_group):
            g = self.level_group
            if g.shape != (A,) or g.min() < -1 or (g.max() + 1) * X * X > self.theta_dim:
                raise ModelError(
                    f"LoweredModel.level_group must have shape ({A},) with groups in [-1, G) and "
                    f"G·X·X <= theta_dim = {self.theta_dim}, got {g}"
                )
        if self.array_encoder is not None and self.hidden != "custom":
            raise ModelError("LoweredModel.array_encoder is for hidden kind 'custom' only")
        if K and (
            self.out_s2.min() < 0
            or self.out_s2.max() >= S
            or self.out_x2.min() < 0
            or self.out_x2.max() >= X  # with bit rows: the OR mask, so x' = (x & and) | or stays in [0, X)
            or self.out_o.min() < 0
            or self.out_o.max() >= self.num_observations
        ):
            raise ModelError("LoweredModel outcome ids out of range (s' in [0, S), x' in [0, X), o in [0, Z))")

    @property
    def bit_rows(self) -> bool:
        """Whether the rows are kept per (s, a, bit) (module docstring) rather than per (s, x, a)."""
        return len(self.row_base) > 0

    def row_of(self, s: int, x: int, a: int) -> int:
        """The row of ``(s, x, a)`` (the kernel's ``rows.row_of``)."""
        X, A = self.num_hidden, self.num_actions
        if not self.bit_rows:
            return (s * X + x) * A + a
        b = int(self.row_bit[s * A + a])
        return int(self.row_base[s * A + a]) + ((x >> b) & 1 if b >= 0 else 0)

    def _check_bit_rows(self, R: int, K: int) -> None:
        S, X, A = self.num_states, self.num_hidden, self.num_actions
        if X & (X - 1) or X < 1:
            raise ModelError(f"bit rows need a hidden index of 2^b values, got X = {X}")
        if self.row_base.shape != (S * A,) or self.row_bit.shape != (S * A,) or self.out_x_and.shape != (K,):
            raise ModelError(
                f"bit rows: row_base and row_bit must have shape ({S * A},) and out_x_and ({K},), got "
                f"{self.row_base.shape}, {self.row_bit.shape} and {self.out_x_and.shape}"
            )
        bits = X.bit_length() - 1
        last = self.row_base + (self.row_bit >= 0)
        if self.row_base.min() < 0 or last.max() >= R or self.row_bit.min() < -1 or self.row_bit.max() >= max(bits, 1):
            raise ModelError(f"bit rows: a (s, a) names a row outside [0, {R}) or a bit outside [-1, {bits})")

    def arrays(self) -> ModelArrays:
        """The fields the compiled search reads, by name (:class:`ModelArrays`)."""
        return ModelArrays(
            self.num_hidden,
            self.num_actions,
            self.legal,
            self.legal_count,
            self.row_start,
            self.row_const,
            self.out_s2,
            self.out_x2,
            self.out_o,
            self.out_reward,
            self.out_done,
            self.out_cum,
            self.out_term_start,
            self.term_coef,
            self.term_fac_start,
            self.fac_var,
            self.fac_pow,
            self.drift_act,
            self.drift_mu,
            float(self.drift_noise),
            self.level_group,
            *((self.row_base, self.row_bit, self.out_x_and) if self.bit_rows else (None, None, None)),
        )

    def sample_root(self, belief, rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
        """``n`` root samples of ``belief`` as kernel arrays ``(x (n,) int64, θ (n, D) float64)``.

        A custom-hidden model with an ``array_encoder`` takes ``belief.sample_arrays(rng, n)`` when
        the belief has it (the BA-MOMDP belief: the same draws as ``sample``, without building an
        object per sample); everything else goes through ``encode_samples(belief.sample(rng, n))``.
        """
        fast = getattr(belief, "sample_arrays", None) if self.array_encoder is not None else None
        if fast is None:
            return self.encode_samples(belief.sample(rng, n))
        x, theta = self.array_encoder(fast(rng, n))
        return self._checked(n, x, theta)

    def _checked(self, n: int, x, theta) -> tuple[np.ndarray, np.ndarray]:
        x = np.ascontiguousarray(x, dtype=np.int64)
        theta = np.ascontiguousarray(theta, dtype=np.float64)
        if x.shape != (n,) or theta.shape != (n, self.theta_dim):
            raise ValueError(
                f"encoded samples must have shapes ({n},) and ({n}, {self.theta_dim}), got {x.shape} and {theta.shape}"
            )
        if n and (x.min() < 0 or x.max() >= self.num_hidden):
            raise ValueError(f"encoded hidden indices must lie in [0, {self.num_hidden})")
        return x, theta

    def state_id(self, s) -> int:
        """The lowered id of model state (or observation) ``s``: ``int(s)`` unless a state_encoder is set."""
        return int(s) if self.state_encoder is None else int(self.state_encoder(s))

    def encode_samples(self, samples) -> tuple[np.ndarray, np.ndarray]:
        """Root samples of a belief as kernel arrays.

        Args:
            samples: what ``belief.sample(rng, n)`` returned: n ints (categorical), an (n, D)
                array (θ), or anything of length n (ignored).

        Returns:
            ``(x, theta)``: int64 (n,) hidden indices and float64 (n, D) parameters.

        Raises:
            ValueError: an index outside [0, X) or a θ of the wrong length.
        """
        n = len(samples)
        if self.hidden == "custom":
            return self._checked(n, *self.encoder(samples))
        if self.hidden == "theta":
            theta = np.ascontiguousarray(samples, dtype=np.float64)
            if theta.shape != (n, self.theta_dim):
                raise ValueError(f"θ samples must have shape ({n}, {self.theta_dim}), got {theta.shape}")
            return np.zeros(n, dtype=np.int64), theta
        theta = np.zeros((n, 0))
        if self.hidden == "ignored":
            return np.zeros(n, dtype=np.int64), theta
        x = np.asarray(samples, dtype=np.int64).reshape(n)
        if n and (x.min() < 0 or x.max() >= self.num_hidden):
            raise ValueError(f"hidden samples must be ints in [0, {self.num_hidden}), got range [{x.min()}, {x.max()}]")
        return x, theta


def _legal_arrays(actions_per_state, num_actions: int) -> tuple[np.ndarray, np.ndarray]:
    S = len(actions_per_state)
    legal = np.zeros((S, num_actions), dtype=np.int64)
    count = np.zeros(S, dtype=np.int64)
    for s, acts in enumerate(actions_per_state):
        legal[s, : len(acts)] = acts
        count[s] = len(acts)
    return legal, count


def build_lowered(
    family: str,
    hidden: str,
    num_states: int,
    num_hidden: int,
    num_actions: int,
    num_observations: int,
    theta_dim: int,
    discount: float,
    actions_per_state,
    terminal,
    rows,
    encoder: Callable | None = None,
    **extra,
) -> LoweredModel:
    """Assemble a :class:`LoweredModel` from per-row outcome lists.

    Args:
        actions_per_state: legal action tuple per state, length S.
        terminal: (S,) bool.
        rows: length S*X*A; each entry ``None`` (no row) or a list of outcomes
            ``(s2, x2, o, reward, done, probability)``, where ``probability`` is a float
            (constant row) or a monomial-term tuple ``((coef, ((var, power), ...)), ...)``.
            A row is constant iff every probability is a float.
        encoder: for ``hidden == "custom"``, the map from belief samples to ``(x, θ)`` arrays.
        extra: the optional LoweredModel fields (``drift_act``, ``drift_mu``, ``drift_noise``,
            ``level_group``, ``array_encoder``).

    Raises:
        ModelError: a constant row whose probabilities do not sum to 1 within 1e-9.
    """
    R = num_states * num_hidden * num_actions
    if len(rows) != R:
        raise ModelError(f"expected {R} rows (S*X*A), got {len(rows)}")
    row_start = np.zeros(R + 1, dtype=np.int64)
    row_const = np.ones(R, dtype=bool)
    s2l, x2l, ol, rl, dl, cuml, tstart = [], [], [], [], [], [], [0]
    coefs, fstart, fvar, fpow = [], [0], [], []
    for r, outs in enumerate(rows):
        outs = outs or []
        const = all(isinstance(o[5], float) for o in outs)
        row_const[r] = const
        acc = 0.0
        for i, (s2, x2, o, rew, done, prob) in enumerate(outs):
            s2l.append(s2)
            x2l.append(x2)
            ol.append(o)
            rl.append(rew)
            dl.append(done)
            terms = ((prob, ()),) if isinstance(prob, float) else prob
            if const:
                acc += prob
                # The last cumulative is forced to 1 (as the Python models do): u < 1 always lands.
                cuml.append(1.0 if i == len(outs) - 1 else acc)
            else:
                cuml.append(np.nan)
            for coef, factors in terms:
                coefs.append(float(coef))
                for var, power in factors:
                    fvar.append(var)
                    fpow.append(power)
                fstart.append(len(fvar))
            tstart.append(len(coefs))
        if const and outs and abs(acc - 1.0) > 1e-9:
            raise ModelError(f"row {r} of the lowered model sums to {acc!r}, not 1")
        row_start[r + 1] = len(s2l)
    legal, count = _legal_arrays(actions_per_state, num_actions)

    def i64(v):
        return np.asarray(v, dtype=np.int64)

    def f64(v):
        return np.asarray(v, dtype=np.float64)

    return LoweredModel(
        family,
        hidden,
        num_states,
        num_hidden,
        num_actions,
        num_observations,
        theta_dim,
        float(discount),
        legal,
        count,
        np.asarray(terminal, dtype=bool),
        row_start,
        row_const,
        i64(s2l),
        i64(x2l),
        i64(ol),
        f64(rl),
        np.asarray(dl, dtype=bool),
        f64(cuml),
        i64(tstart),
        f64(coefs),
        i64(fstart),
        i64(fvar),
        i64(fpow),
        encoder,
        **extra,
    )
