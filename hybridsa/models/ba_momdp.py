"""The BA-MOMDP of seed Ch.6 (Def. 7, eq. 11): a discretised θ̃ whose dynamics are learnt.

The continuous behaviour space of a :class:`~hybridsa.models.cont_momdp.ContMOMDP` is replaced
by L points ``θ̃_1 .. θ̃_L`` on the simplex (seed §6.2: tiredness 0, 1/3, 2/3, 1).  A human action
``a`` moves the observable state by the mixture at the current level (eq. 3 at θ̃) and the level
by unknown probabilities ``λ^a_{θ̃θ̃'}`` (eq. 11):

    T(s, θ̃, a, s', θ̃') = T(s, a, s' | θ̃) · λ^a_{θ̃θ̃'}.

λ has Dirichlet counts φ from a uniform prior; the joint belief over ``(θ̃, φ)`` is
:class:`hybridsa.beliefs.BAMOMDPBelief` (Algorithm 1 with top-K approximate belief monitoring).
Autonomy actions leave θ̃ unchanged and learn nothing about λ (``hidden_key(a) = None``).

BAMCP on it is the one MCTS engine with root sampling from that belief: each simulation draws
``(θ̃, φ)`` (a :class:`~hybridsa.beliefs.dirichlet.BAMOMDPSample`) and ``step`` moves θ̃ with
that φ held fixed for the whole simulation.
"""

from __future__ import annotations

from bisect import bisect_right

import numpy as np

from hybridsa.beliefs.dirichlet import BAMOMDPBelief
from hybridsa.models.cont_momdp import ContMOMDP, check_simplex
from hybridsa.types import FastRNG, ModelError, bad_indices

SEED_LEVELS = (0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0)  # seed §6.2: four tiredness points


class BAMOMDP:
    """The SAS BA-MOMDP built from the behaviour MDPs of a cont-MOMDP.

    Args:
        cont: the cont-MOMDP whose behaviours, autonomy, rewards and terminals are reused (its
            drift is *not*: that is what the BA-MOMDP learns).
        levels: shape (L, K), the discrete hidden states θ̃ on the simplex.
        b0: shape (L,), the initial belief over θ̃ (default: all mass on the level nearest the
            cont-MOMDP's ``theta0``, the known start).
        prior: Dirichlet pseudo-counts of λ, a scalar (1: uniform, the seed's choice) or shape
            (A_h, L, L).
        top_k: hypotheses ``(θ̃, φ)`` kept by the belief after each update (None: exact).

    Raises:
        ModelError: for levels off the simplex or of the wrong width, or a bad b0.
    """

    def __init__(self, cont: ContMOMDP, levels, b0=None, prior=1.0, top_k: int | None = 100):
        lv = check_simplex(levels, "levels")
        if lv.ndim != 2 or lv.shape[1] != cont.K:
            raise ModelError(f"levels must have shape (L, K={cont.K}), got {lv.shape}")
        L = lv.shape[0]
        if b0 is None:
            b0 = np.zeros(L)
            b0[int(np.argmin(np.abs(lv - cont.theta0).sum(axis=1)))] = 1.0
        b0 = np.asarray(b0, dtype=float)
        if b0.shape != (L,) or np.any(b0 < 0) or abs(b0.sum() - 1.0) > 1e-9:
            raise ModelError(f"b0 must be a probability vector of shape ({L},), got {b0}")
        self.cont, self.levels, self.b0, self.prior, self.top_k = cont, lv, b0, prior, top_k
        self.num_levels, self.num_human, self.num_actions = L, cont.num_human, cont.num_actions
        self.num_states, self.discount = cont.num_states, cont.discount
        self.initial_state, self.info = cont.initial_state, dict(cont.info)
        # level_T[a, l, s, s'] = Σ_i θ̃_l,i T_i(s, a, s') for human actions (eq. 3 at each level).
        self.level_T = np.einsum("lk,kast->alst", lv, cont.human)
        self._compile()

    def _compile(self) -> None:
        S = self.num_states
        self._acts = self.cont._acts
        self._term, self._R = self.cont._term, self.cont._R
        self._rows = []  # [a][l][s] -> (support, cumulative) for human actions
        for a in range(self.num_human):
            per_level = []
            for l in range(self.num_levels):
                rows = []
                for s in range(S):
                    cols = np.flatnonzero(self.level_T[a, l, s] > 0)
                    cum = np.cumsum(self.level_T[a, l, s, cols])
                    cum[-1] = 1.0
                    rows.append(([int(j) for j in cols], cum.tolist()))
                per_level.append(rows)
            self._rows.append(per_level)
        self._arows = self.cont._arows

    # ----- the Model contract -----
    def actions(self, s) -> tuple[int, ...]:
        return self._acts

    def is_terminal(self, s) -> bool:
        return self._term[s]

    def hidden_key(self, a: int) -> int | None:
        """The λ group of action ``a``: its own for a human action, None (θ̃ fixed) for autonomy."""
        return a if 0 <= a < self.num_human else None

    def step(self, s: int, x, a: int, rng: FastRNG):
        """Sample ``(s', x', r, done, s')`` with ``x = (θ̃, φ)`` a BAMOMDPSample (eq. 11).

        The observable step uses the current level θ̃; then θ̃' ~ φ[a, θ̃] (human actions only).
        """
        if not (0 <= a < self.num_actions and 0 <= s < self.num_states):  # a < 0 would index _hrows[-1]
            raise bad_indices("BAMOMDP.step", (s, self.num_states, "state s"), (a, self.num_actions, "action a"))
        if self._term[s]:
            return s, x, 0.0, True, s
        u = rng.random()
        if a < self.num_human:
            sup, cum = self._rows[a][x.theta_index][s]
            x2 = x.advance(a, rng)
        else:
            sup, cum = self._arows[a - self.num_human][s]
            x2 = x
        s2 = sup[bisect_right(cum, u)] if len(sup) > 1 else sup[0]
        return s2, x2, self._R[s][s2], self._term[s2], s2

    def lower(self):
        """This model as arrays for the compiled search (family "bamomdp"; hybridsa/models/lowered.py).

        The discrete hidden index is the level θ̃ (X = L) and the static parameters are the
        root-sampled dynamics φ, flattened from shape (G, L, L) (D = G·L·L).  A human action's row
        ``(s, θ̃_l, a)`` is the constant row ``level_T[a, l, s, ·]`` over ``s'``, and after the step
        the kernel draws ``θ̃_l' ~ φ[a, l, ·]`` (``level_group[a] = a``), the two draws of
        :meth:`step`; so ``P(s', θ̃_l') = level_T[a, l, s, s'] · φ[a, l, l']`` (eq. 11).  An autonomy
        row keeps the level (``level_group = -1``); a terminal state's row is the absorbing
        ``(s, θ̃, 0, done)`` step.
        """
        from hybridsa.models.lowered import build_lowered

        S, L, A, nh = self.num_states, self.num_levels, self.num_actions, self.num_human
        G = max(nh, 1)
        rows = []
        for s in range(S):
            for lv in range(L):
                for a in range(A):
                    if self._term[s]:
                        rows.append([(s, lv, s, 0.0, True, 1.0)])
                        continue
                    sup, cum = self._rows[a][lv][s] if a < nh else self._arows[a - nh][s]
                    probs = np.diff(cum, prepend=0.0)
                    rows.append(
                        [
                            (s2, lv, s2, float(self._R[s][s2]), bool(self._term[s2]), float(p))
                            for s2, p in zip(sup, probs)
                        ]
                    )
        group = np.array([a if a < nh else -1 for a in range(A)], dtype=np.int64)
        return build_lowered(
            "bamomdp",
            "custom",
            S,
            L,
            A,
            S,
            G * L * L,
            self.discount,
            [self._acts] * S,
            np.asarray(self._term, dtype=bool),
            rows,
            encoder=_encode_samples,
            array_encoder=_encode_arrays,
            level_group=group,
        )

    # ----- what the belief consumes -----
    def obs_likelihood(self, s: int, a: int, s2: int, idx: np.ndarray) -> np.ndarray:
        """``P(s2 | s, a, θ̃_l)`` for the level indices ``idx`` (vectorised), shape (len(idx),)."""
        if a < self.num_human:
            return self.level_T[a, idx, s, s2]
        return np.full(len(idx), self.cont.auto[a - self.num_human, s, s2])

    def belief(self, top_k: int | None | str = "model", prior=None) -> BAMOMDPBelief:
        """The joint ``(θ̃, φ)`` belief of Algorithm 1 at ``b0`` with zero counts.

        Args:
            top_k: hypotheses kept ("model": the model's ``top_k``).
            prior: Dirichlet pseudo-counts (None: the model's ``prior``).
        """
        return BAMOMDPBelief(
            self.obs_likelihood,
            self.levels,
            self.b0,
            num_keys=max(self.num_human, 1),
            hidden_key=self.hidden_key,
            prior=self.prior if prior is None else prior,
            top_k=self.top_k if top_k == "model" else top_k,
            vectorised=True,
        )

    def __repr__(self) -> str:
        return f"BAMOMDP(L={self.num_levels}, K={self.cont.K}, S={self.num_states}, top_k={self.top_k})"


def _encode_samples(samples) -> tuple[np.ndarray, np.ndarray]:
    """BAMOMDPSamples -> ``(θ̃ indices (n,), φ flattened (n, G·L·L))`` for the compiled search."""
    n = len(samples)
    x = np.fromiter((smp.theta_index for smp in samples), dtype=np.int64, count=n)
    theta = np.array([smp.phi for smp in samples], dtype=np.float64).reshape(n, -1)
    return x, theta


def _encode_arrays(arrays) -> tuple[np.ndarray, np.ndarray]:
    """``BAMOMDPBelief.sample_arrays`` output ``(θ̃ (n,), φ (n, G, L, L))`` -> ``(θ̃, φ (n, G·L·L))``."""
    idx, phi = arrays
    return idx, phi.reshape(len(idx), -1)
