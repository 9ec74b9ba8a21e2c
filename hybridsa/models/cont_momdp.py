"""The cont-MOMDP of seed Ch.6 (Def. 4-6, eq. 3-10): K behaviour MDPs mixed by a drifting θ.

The human is described by K behaviour MDPs ``T_1 .. T_K`` (Def. 4) and a hidden behaviour
``θ`` on the (K-1)-simplex.  A human action moves the observable state by the mixture (eq. 3)

    T(s, a, s' | θ) = Σ_i θ_i T_i(s, a, s'),

and then θ drifts (eq. 4-6): ``Δθ ~ N(μ_{s,a}, Σ)`` on the zero-sum subspace, each component
is clipped to [0, 1] and the vector is renormalised.  An autonomy action moves the state by
``T_auto`` and leaves θ unchanged (Def. 6, eq. 10).  The observation is ``s'`` (eq. 9).

Noise on the zero-sum subspace: ``Σ = σ² K/(K-1) (I - 11ᵀ/K)``, i.e. ``ε = σ √(K/(K-1)) (z - z̄)``
with ``z ~ N(0, I_K)``.  Every component then has marginal variance exactly σ², so with K = 2 the
tiredness ``θ_2`` moves by ``N(μ_2, σ²)`` as in seed §6.2 eq. 12 (and ``θ_1 = 1 - θ_2``).

The model is what the engine and :class:`hybridsa.beliefs.ParticleFilter` consume:

* ``step(s, θ, a, rng) -> (s', θ', r, done, s')`` with θ a list of K floats (the engine turns
  particle rows into lists); a new list is returned, θ is never mutated;
* ``likelihood(s, a, s2, o, thetas (M, K)) -> (M,)`` (eq. 3, vectorised over particles);
* ``drift_batch(thetas (M, K), s, a, np_rng) -> (M, K)`` (eq. 4-6, the filter's transition);
* ``particle_belief(...)``: the filter with ``drift='after'`` -- weigh with θ_t, then move, the
  order of eq. 8 (the observable step uses the pre-drift θ).

Shapes: ``K`` behaviours, ``S`` observable states, ``A_h`` human actions (ids ``0..A_h-1``),
``A_auto`` autonomy actions (ids ``A_h..A_h+A_auto-1``).
"""

from __future__ import annotations

import math
from bisect import bisect_right

import numpy as np

from hybridsa.beliefs.particles import ParticleFilter
from hybridsa.models.mdp import validate_stochastic
from hybridsa.types import FastRNG, ModelError, bad_indices


def _check_stochastic(P: np.ndarray, what: str, axes: tuple[str, ...]) -> None:
    """Raise ModelError naming the first row (last axis) of ``P`` that is not a distribution."""
    validate_stochastic(P, what, axes)


def check_simplex(theta, what: str = "theta") -> np.ndarray:
    """Validate one point or rows (M, K) of the simplex; returns a float array."""
    th = np.asarray(theta, dtype=float)
    if th.ndim not in (1, 2) or th.shape[-1] < 1:
        raise ModelError(f"{what} must have shape (K,) or (M, K), got {th.shape}")
    if np.any(th < -1e-12) or np.any(np.abs(th.sum(axis=-1) - 1.0) > 1e-9):
        raise ModelError(f"{what} must lie on the simplex (entries >= 0, summing to 1), got {th}")
    return th


def clip_renormalise(y: np.ndarray) -> np.ndarray:
    """Eq. 5-6: clip each component to [0, 1], then divide each row by its sum.

    Args:
        y: shape (K,) or (M, K), ``θ + Δθ`` with ``Σ Δθ = 0``, so every row sums to 1 and at
            least one entry is positive (the sum after clipping is then > 0).

    Returns:
        the same shape, on the simplex.
    """
    c = np.clip(y, 0.0, 1.0)
    return c / c.sum(axis=-1, keepdims=True)


class ContMOMDP:
    """The SAS cont-MOMDP (Def. 6); with ``auto=None`` the human cont-MOMDP (Def. 5).

    Args:
        human: shape (K, A_h, S, S), ``T_i(s, a, s')`` of the K behaviour MDPs (Def. 4).
        drift_mean: μ of eq. 4, zero-sum, shape (K,) (every human action and state), (A_h, K)
            or (S, A_h, K).
        sigma: σ ≥ 0, the per-component standard deviation of the drift noise (module docstring).
        reward: shape (S, S), ``R(s, s')`` of every step (a cost is negative); rewards from
            terminal states are ignored (nothing happens there).
        initial_state: ``s̄_o``, an int in ``[0, S)``.
        theta0: shape (K,), the known start behaviour (``b_0`` is a point mass; seed §6.2).
        auto: shape (A_auto, S, S), ``T_auto`` (Def. 6), or None (no autonomy actions).
        terminal: shape (S,) bool, absorbing states (the episode ends on entering one).
        discount: γ in (0, 1].
        info: free-form metadata (e.g. the n of ``μ = 1/n``).

    Raises:
        ModelError: naming the behaviour/action/state of a row that is not a distribution, the
            state/action of a drift mean that is not zero-sum, or a bad shape.
    """

    def __init__(
        self,
        human,
        drift_mean,
        sigma: float,
        reward,
        initial_state: int,
        theta0,
        auto=None,
        terminal=None,
        discount: float = 1.0,
        info: dict | None = None,
    ):
        H = np.asarray(human, dtype=float)
        if H.ndim != 4 or H.shape[2] != H.shape[3]:
            raise ModelError(f"human must have shape (K, A_h, S, S), got {H.shape}")
        K, Ah, S, _ = H.shape
        _check_stochastic(H, "human", ("behaviour", "a", "s"))
        Au = np.zeros((0, S, S)) if auto is None else np.asarray(auto, dtype=float)
        if Au.ndim != 3 or Au.shape[1:] != (S, S):
            raise ModelError(f"auto must have shape (A_auto, S, S)=(., {S}, {S}), got {Au.shape}")
        _check_stochastic(Au, "auto", ("a", "s"))
        mu = np.asarray(drift_mean, dtype=float)
        if mu.shape == (K,):
            mu = np.broadcast_to(mu, (S, Ah, K))
        elif mu.shape == (Ah, K):
            mu = np.broadcast_to(mu[None], (S, Ah, K))
        elif mu.shape != (S, Ah, K):
            raise ModelError(
                f"drift_mean must have shape (K,), (A_h, K) or (S, A_h, K) with K={K}, A_h={Ah}, S={S}; got {mu.shape}"
            )
        bad = np.argwhere(np.abs(mu.sum(axis=-1)) > 1e-9)
        if len(bad):
            s, a = (int(i) for i in bad[0])
            raise ModelError(
                f"drift_mean at s={s}, a={a} sums to {mu[s, a].sum()!r}: eq. 4 puts Δθ on the zero-sum subspace"
            )
        if not sigma >= 0 or not math.isfinite(sigma):
            raise ModelError(f"sigma must be finite and >= 0, got {sigma}")
        R = np.asarray(reward, dtype=float)
        if R.shape != (S, S) or not np.all(np.isfinite(R)):
            raise ModelError(f"reward must be a finite (S, S)=({S}, {S}) array, got shape {R.shape}")
        term = np.zeros(S, dtype=bool) if terminal is None else np.asarray(terminal, dtype=bool)
        if term.shape != (S,):
            raise ModelError(f"terminal must have shape ({S},), got {term.shape}")
        if not 0 <= int(initial_state) < S:
            raise ModelError(f"initial_state {initial_state} is not in [0, {S})")
        th0 = check_simplex(theta0, "theta0")
        if th0.shape != (K,):
            raise ModelError(f"theta0 must have shape ({K},), got {th0.shape}")
        if not 0.0 < discount <= 1.0:
            raise ModelError(f"discount must lie in (0, 1], got {discount}")
        self.human, self.auto, self.drift_mean, self.sigma = H, Au, np.ascontiguousarray(mu), float(sigma)
        self.reward, self.terminal, self.theta0 = R, term, th0
        self.K, self.num_human, self.num_states = K, Ah, S
        self.num_actions = Ah + Au.shape[0]
        self.initial_state, self.discount, self.info = int(initial_state), float(discount), dict(info or {})
        # Noise scale so that every component of Δθ has variance σ² (module docstring).
        self._scale = self.sigma * math.sqrt(K / (K - 1)) if K > 1 else 0.0
        self._compile()

    # ----- hot-path tables (plain lists: list indexing is ~10x cheaper than numpy scalars) -----
    def _compile(self) -> None:
        K, S = self.K, self.num_states
        self._acts = tuple(range(self.num_actions))
        self._term = self.terminal.tolist()
        self._R = self.reward.tolist()
        # Human rows: [(s2, (p_1..p_K)), ...] over the union of the behaviours' supports.
        self._hrows = []
        for a in range(self.num_human):
            rows = []
            for s in range(S):
                cols = np.flatnonzero(self.human[:, a, s].sum(axis=0) > 0)
                rows.append([(int(j), tuple(self.human[:, a, s, j].tolist())) for j in cols])
            self._hrows.append(rows)
        self._arows = []
        for a in range(self.auto.shape[0]):
            rows = []
            for s in range(S):
                cols = np.flatnonzero(self.auto[a, s] > 0)
                cum = np.cumsum(self.auto[a, s, cols])
                cum[-1] = 1.0
                rows.append(([int(j) for j in cols], cum.tolist()))
            self._arows.append(rows)
        self._mu = [[self.drift_mean[s, a].tolist() for a in range(self.num_human)] for s in range(S)]
        self._k2 = K == 2

    # ----- the Model contract -----
    def actions(self, s) -> tuple[int, ...]:
        return self._acts

    def is_terminal(self, s) -> bool:
        return self._term[s]

    def is_human(self, a: int) -> bool:
        """Whether action ``a`` hands control to the human (and so moves θ)."""
        return 0 <= a < self.num_human

    def step(self, s: int, x, a: int, rng: FastRNG):
        """Sample ``(s', θ', r, done, s')``: eq. 3 with the current θ, then eq. 4-6 (human only).

        Args:
            s: observable state; x: θ, a sequence of K floats on the simplex; a: action id.
            rng: the scalar stream.
        """
        if not (0 <= a < self.num_actions and 0 <= s < self.num_states):  # a < 0 would index _hrows[-1]
            raise bad_indices("ContMOMDP.step", (s, self.num_states, "state s"), (a, self.num_actions, "action a"))
        if self._term[s]:
            return s, x, 0.0, True, s
        u = rng.random()
        if a < self.num_human:
            rows = self._hrows[a][s]
            s2, acc = rows[-1][0], 0.0
            if self._k2:
                t0, t1 = x[0], x[1]
                for j, p in rows:
                    acc += t0 * p[0] + t1 * p[1]
                    if u < acc:
                        s2 = j
                        break
            else:
                for j, p in rows:
                    acc += sum(t * q for t, q in zip(x, p))
                    if u < acc:
                        s2 = j
                        break
            x2 = self.drift(x, s, a, rng)
        else:
            sup, cum = self._arows[a - self.num_human][s]
            s2 = sup[bisect_right(cum, u)] if len(sup) > 1 else sup[0]
            x2 = x
        return s2, x2, self._R[s][s2], self._term[s2], s2

    def drift(self, x, s: int, a: int, rng: FastRNG) -> list[float]:
        """One draw of eq. 4-6 for a human action: ``θ' = clip(θ + μ + ε) / sum`` (a new list)."""
        mu = self._mu[s][a]
        if self._k2:
            # K = 2: the zero-sum noise is (−d, d) with d ~ N(0, σ²); clipping keeps the sum at 1.
            t = x[1] + mu[1] + (rng.gauss(0.0, self.sigma) if self.sigma > 0 else 0.0)
            t = 0.0 if t < 0.0 else (min(t, 1.0))
            return [1.0 - t, t]
        K, c = self.K, self._scale
        z = [rng.gauss(0.0, 1.0) for _ in range(K)] if c > 0 else [0.0] * K
        zbar = sum(z) / K
        y = [min(max(x[i] + mu[i] + c * (z[i] - zbar), 0.0), 1.0) for i in range(K)]
        tot = sum(y)
        return [v / tot for v in y]

    def lower(self):
        """This model as arrays for the compiled search (family "contmomdp"; hybridsa/models/lowered.py).

        X = 1 and θ (D = K) is the root sample of the particle filter, which then drifts: a human
        row ``(s, a)`` has the outcomes of :meth:`step` (the union of the behaviours' supports, in
        the same order) with probability ``Σ_i θ_i T_i(s, a, s')``, a linear polynomial in θ, and
        after it θ drifts by ``drift_mean[s, a]`` and noise (``drift_noise`` is σ for K = 2, whose
        kernel path draws one normal as :meth:`drift` does, and ``σ √(K/(K-1))`` otherwise).  An
        autonomy row is constant and leaves θ alone; a terminal state has no rows (nothing happens).
        """
        from hybridsa.models.lowered import build_lowered

        S, A, Ah, K = self.num_states, self.num_actions, self.num_human, self.K
        rows: list = [None] * (S * A)
        for s in range(S):
            if self._term[s]:
                continue
            for a in range(Ah):
                rows[s * A + a] = [
                    (
                        j,
                        0,
                        j,
                        float(self._R[s][j]),
                        bool(self._term[j]),
                        tuple((float(q), ((i, 1),)) for i, q in enumerate(p) if q > 0) or ((0.0, ()),),
                    )
                    for j, p in self._hrows[a][s]
                ]
            for b, arows in enumerate(self._arows):
                sup, cum = arows[s]
                probs = np.diff(cum, prepend=0.0)
                rows[s * A + Ah + b] = [
                    (j, 0, j, float(self._R[s][j]), bool(self._term[j]), float(p)) for j, p in zip(sup, probs)
                ]
        mu = np.zeros((S, A, K))
        mu[:, :Ah] = self.drift_mean
        return build_lowered(
            "contmomdp",
            "theta",
            S,
            1,
            A,
            S,
            K,
            self.discount,
            [self._acts] * S,
            self.terminal,
            rows,
            drift_act=np.arange(A) < Ah,
            drift_mu=mu,
            drift_noise=self.sigma if self._k2 else self._scale,
        )

    # ----- explicit one-step model (hybridsa/learn/lookahead.py) -----
    def predictive(self, s: int, a: int, belief) -> list[tuple[int, int, float]]:
        """``[(s2, s2, P_b(s2 | s, a))]`` for outcomes of positive probability under ``belief``.

        Eq. 3 is linear in θ, so the predictive of a human action is its row at the belief's mean θ
        (``belief.mean()``, shape (K,): the weighted particle mean); an autonomy row does not depend on θ.
        """
        if a < self.num_human:
            probs = np.asarray(belief.mean(), dtype=float) @ self.human[:, a, s]
        else:
            probs = self.auto[a - self.num_human, s]
        return [(int(j), int(j), float(probs[j])) for j in np.flatnonzero(probs > 1e-15)]

    def expected_reward(self, s: int, a: int, belief) -> float:
        """``E_b[R(s, s2)]`` over :meth:`predictive` (0 from a terminal state: nothing happens there)."""
        if self._term[s]:
            return 0.0
        return float(sum(p * self._R[s][j] for j, _, p in self.predictive(s, a, belief)))

    # ----- what the particle filter consumes -----
    def transition_prob(self, s: int, theta, a: int, s2: int) -> float:
        """Eq. 3 (human) or ``T_auto`` (eq. 10): ``P(s2 | s, a, θ)``."""
        if a < self.num_human:
            return float(np.asarray(theta, dtype=float) @ self.human[:, a, s, s2])
        return float(self.auto[a - self.num_human, s, s2])

    def likelihood(self, s: int, a: int, s2: int, o, thetas: np.ndarray) -> np.ndarray:
        """``P(s2 | s, a, θ_m)`` for every particle, shape (M,) from thetas (M, K); ``o`` is s2."""
        thetas = np.asarray(thetas, dtype=float)
        if a < self.num_human:
            return thetas @ self.human[:, a, s, s2]
        return np.full(thetas.shape[0], self.auto[a - self.num_human, s, s2])

    def drift_batch(self, thetas: np.ndarray, s: int, a: int, rng: np.random.Generator) -> np.ndarray:
        """Eq. 4-6 for every row of ``thetas`` (M, K) (a new array); autonomy actions copy θ."""
        thetas = np.asarray(thetas, dtype=float)
        if a >= self.num_human or self._term[s]:
            return thetas.copy()
        m = thetas.shape[0]
        mu = self.drift_mean[s, a]
        if self._k2:
            d = mu[1] + (rng.normal(0.0, self.sigma, m) if self.sigma > 0 else 0.0)
            t = np.clip(thetas[:, 1] + d, 0.0, 1.0)
            return np.column_stack([1.0 - t, t])
        z = rng.standard_normal((m, self.K)) if self._scale > 0 else np.zeros((m, self.K))
        eps = self._scale * (z - z.mean(axis=1, keepdims=True))
        return clip_renormalise(thetas + mu + eps)

    def particle_belief(
        self, num_particles: int, seed, *, jitter_var: float = 0.0, resample_threshold: float | None = None, theta0=None
    ) -> ParticleFilter:
        """The cont-MOMDP belief: M particles at ``theta0`` (default the model's), drift as transition.

        Args:
            num_particles: M.
            seed: the filter's seed (resampling and drift are random).
            jitter_var: Gaussian jitter after resampling, projected onto the simplex; 0 (default)
                because the drift noise already keeps the particles diverse.
            resample_threshold: None resamples after every update (seed); else an ESS fraction.
            theta0: a point (K,) or particles (M, K) to start from.
        """
        th = self.theta0 if theta0 is None else check_simplex(theta0, "theta0")
        particles = np.tile(th, (num_particles, 1)) if th.ndim == 1 else th
        return ParticleFilter(
            self.likelihood,
            particles,
            seed=seed,
            resample_threshold=resample_threshold,
            jitter_var=jitter_var,
            domain="simplex",
            transition_sampler=self.drift_batch,
            drift="after",
        )

    def __repr__(self) -> str:
        return (
            f"ContMOMDP(K={self.K}, S={self.num_states}, A_h={self.num_human}, "
            f"A_auto={self.auto.shape[0]}, sigma={self.sigma})"
        )
