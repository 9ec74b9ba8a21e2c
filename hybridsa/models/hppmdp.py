"""HP²-MDP (seed Ch.5 Def. 2): a tabular MDP whose transition probabilities are polynomials in θ.

The observable state ``s`` is an integer; the hidden part ``x`` is the static parameter vector
θ on the box [0,1]^N or the simplex.  Every row ``T(s, a, ·)(θ)`` is a set of Bernstein
polynomials, validated at construction (seed eq. 3: they sum to 1 identically and lie in
[0, 1] on the domain).

The model serves four clients:

* the MCTS engine (BAMCP): ``step(s, θ, a, rng)`` evaluates only the outcome polynomials of the
  row it needs, at the root-sampled θ, from a precomputed monomial form (a few multiply-adds for
  the linear and bilinear polynomials of the seed's domains, no numpy call in the hot path);
* :class:`~hybridsa.beliefs.PolynomialBelief`: ``likelihood(s, a, s2, o)`` is the outcome
  polynomial itself, so the posterior stays exact;
* the particle beliefs: ``particle_likelihood(s, a, s2, o, thetas (M, N)) -> (M,)``;
* the exact solver: ``predictive`` / ``expected_reward`` / ``is_terminal``.
"""

from __future__ import annotations

from bisect import bisect_right
from collections.abc import Mapping
from itertools import accumulate
from typing import Any

import numpy as np

from hybridsa.beliefs.bernstein import BernsteinPoly, FactoredPoly
from hybridsa.beliefs.bernstein_ops import validate_transition_polys
from hybridsa.beliefs.particles import ParticleFilter, WeightedParticles
from hybridsa.beliefs.polynomial import PolynomialBelief
from hybridsa.models.memo import per_model
from hybridsa.models.outcome_poly import transition_likelihood
from hybridsa.types import FastRNG, ModelError, bad_indices

Poly = BernsteinPoly | FactoredPoly


def _dense(p: Poly) -> BernsteinPoly:
    return p.to_dense() if isinstance(p, FactoredPoly) else p


def _constant(c: float, domain: str, dim: int) -> Poly:
    """A θ-free probability.  On the box it is a factor on θ_0 alone, not a dense polynomial
    over all N variables: a dense one would merge every group of a factored belief on the first
    such outcome (e.g. a robot's known success rate), making the posterior tensor exponential in N.
    The evidence is unchanged (the factor still multiplies the density by ``c``)."""
    if domain == "box" and dim > 1:
        return FactoredPoly({(0,): BernsteinPoly.constant(c, "box", 1)}, dim)
    return BernsteinPoly.constant(c, domain, dim)


def _monomial_terms(p: Poly) -> tuple[tuple[float, tuple[tuple[int, int], ...]], ...]:
    """``((coef, ((var, power), ...)), ...)``: the polynomial as a sum of monomials, zeros dropped."""
    terms = []
    for exps, c in _dense(p).to_monomials(tol=1e-15).items():
        if c != 0.0:
            terms.append((float(c), tuple((i, int(k)) for i, k in enumerate(exps) if k)))
    return tuple(terms)


def _eval_terms(terms, theta) -> float:
    total = 0.0
    for c, factors in terms:
        for i, k in factors:
            c *= theta[i] if k == 1 else theta[i] ** k
        total += c
    return total


class HPPMDP:
    """An HP²-MDP with integer observable states and static polynomial parameters θ.

    Args:
        num_states: S.
        num_actions: A.
        transitions: ``{(s, a): {s2: poly}}`` — a missing ``(s, a)`` makes ``a`` illegal in ``s``;
            a state with no row is absorbing (terminal).  ``poly`` is a BernsteinPoly (box or
            simplex), a FactoredPoly, or a float constant.
        rewards: ``{(s, a): r}`` or an (S, A) array: reward of acting (a cost is negative).
        outcome_rewards: optional ``{(s, a, s2): r}`` added when ``s2`` follows ``(s, a)``.
        domain: "box" or "simplex"; dim: N.
        discount: gamma (1 for the seed's SSPs).
        prior: prior density (BernsteinPoly/FactoredPoly; None: uniform).
        groups: variable groups of a factored prior/posterior (box only; seed Example 1).
        degree_cap / reduce_method / reduce_every / reduce_to: forwarded to the exact belief
            (:class:`PolynomialBelief`; ``reduce_every`` is the seed's fixed-schedule reduction).

    Raises:
        ModelError: a row that does not sum to 1 or leaves [0, 1], naming (s, a) and s2.
    """

    def __init__(
        self,
        num_states: int,
        num_actions: int,
        transitions: Mapping,
        rewards,
        outcome_rewards: Mapping | None = None,
        domain: str = "box",
        dim: int = 1,
        discount: float = 1.0,
        prior: Poly | None = None,
        groups=None,
        degree_cap=None,
        reduce_method: str = "positive",
        reduce_every: int | None = None,
        reduce_to=None,
    ):
        self.num_states, self.num_actions = int(num_states), int(num_actions)
        self.domain, self.dim, self.discount = domain, int(dim), float(discount)
        if not 0.0 <= self.discount <= 1.0:
            raise ModelError(f"discount must lie in [0, 1], got {discount}")
        rows: dict[tuple[int, int], dict[int, Poly]] = {}
        for (s, a), outs in transitions.items():
            if not (0 <= s < self.num_states and 0 <= a < self.num_actions):
                raise ModelError(f"transition row (s={s}, a={a}) is outside S={num_states}, A={num_actions}")
            row = {}
            for s2, p in outs.items():
                if not 0 <= s2 < self.num_states:
                    raise ModelError(f"row (s={s}, a={a}): successor {s2} is outside 0..{num_states - 1}")
                row[int(s2)] = _constant(float(p), domain, dim) if np.isscalar(p) else p
            rows[(int(s), int(a))] = row
        validate_transition_polys(rows)
        self.rows = rows
        R = np.zeros((self.num_states, self.num_actions))
        if isinstance(rewards, Mapping):
            for (s, a), r in rewards.items():
                R[s, a] = r
        else:
            R = np.asarray(rewards, dtype=float)
            if R.shape != (self.num_states, self.num_actions):
                raise ModelError(f"rewards must have shape ({num_states}, {num_actions}), got {R.shape}")
        self.R = R
        self.outcome_rewards = dict(outcome_rewards or {})
        self.prior_density, self.groups = prior, groups
        self.degree_cap, self.reduce_method = degree_cap, reduce_method
        self.reduce_every, self.reduce_to = reduce_every, reduce_to
        acts: list[list[int]] = [[] for _ in range(self.num_states)]
        for s, a in sorted(rows):
            acts[s].append(a)
        self.terminal = np.array([not a for a in acts])
        self._actions = [tuple(a) if a else (0,) for a in acts]
        # Hot-path tables: per (s, a), the outcomes' step results, and either their cumulative
        # probabilities (a row that does not depend on θ, e.g. a robot's own action: one bisect) or
        # None, with the monomial terms evaluated at the simulation's θ outcome by outcome (caching
        # them per θ measured slower on Grid5, whose rows are all θ-dependent and rarely repeat).
        self._fast: dict[tuple[int, int], tuple] = {}
        self._terms: dict[tuple[int, int], list] = {}
        for (s, a), row in rows.items():
            outs = [
                (s2, float(R[s, a] + self.outcome_rewards.get((s, a, s2), 0.0)), bool(self.terminal[s2])) for s2 in row
            ]
            terms = [_monomial_terms(p) for p in row.values()]
            constant = all(all(not f for _, f in t) for t in terms)
            cum = list(accumulate(sum(c for c, _ in t) for t in terms)) if constant else None
            if cum is not None:
                cum[-1] = 1.0  # u < 1 always lands on an outcome; absorbs round-off (rows sum to 1)
            self._fast[(s, a)], self._terms[(s, a)] = (outs, cum), terms

    # ----- generative model (engine hot path) -----
    def actions(self, s: int) -> tuple[int, ...]:
        return self._actions[s]

    def is_terminal(self, s: int) -> bool:
        return bool(self.terminal[s])

    def step(self, s: int, theta, a: int, rng: FastRNG):
        """Sample ``s2 ~ T(s, a, ·)(θ)``; θ is carried unchanged (static parameters).

        Raises:
            IndexRangeError: ``s`` / ``a`` out of range, or ``a`` has no row in ``s`` (illegal or terminal).
        """
        row = self._fast.get((s, a))
        if row is None:
            raise bad_indices(
                "HPPMDP.step",
                (s, self.num_states, "state s"),
                (a, self.num_actions, "action a"),
                missing="the action is not available in this state",
            )
        outs, cum = row
        if cum is not None:  # a row that does not depend on θ: one bisect
            s2, r, done = outs[bisect_right(cum, rng.random())]
            return s2, theta, r, done, s2
        u, acc = rng.random(), 0.0
        for out, t in zip(outs, self._terms[(s, a)]):
            acc += _eval_terms(t, theta)
            if u < acc:
                break
        s2, r, done = out  # the last outcome absorbs round-off (rows sum to 1 within 1e-9)
        return s2, theta, r, done, s2

    def lower(self):
        """This model as arrays for the compiled search (family "hppmdp"; hybridsa/models/lowered.py).

        X = 1 (θ is the static continuous part, D = dim); each row's outcome polynomials are the
        monomial terms :meth:`step` evaluates, in the same order; a θ-free row keeps its
        cumulative probabilities.  The observation id is ``s'``.
        """
        from hybridsa.models.lowered import build_lowered

        S, A = self.num_states, self.num_actions
        rows: list = [None] * (S * A)
        for (s, a), (outs, cum) in self._fast.items():
            terms = self._terms[(s, a)]
            if cum is not None:
                probs = [float(p) for p in np.diff(cum, prepend=0.0)]
            else:
                probs = [tuple(t) if t else ((0.0, ()),) for t in terms]
            rows[s * A + a] = [(s2, 0, s2, r, done, p) for (s2, r, done), p in zip(outs, probs)]
        return build_lowered("hppmdp", "theta", S, 1, A, S, self.dim, self.discount, self._actions, self.terminal, rows)

    def outcome_probs(self, s: int, a: int, theta) -> dict[int, float]:
        """``{s2: T(s, a, s2)(θ)}`` for one θ."""
        outs = self._fast[(s, a)][0]
        return {o[0]: _eval_terms(t, theta) for o, t in zip(outs, self._terms[(s, a)])}

    def mdp_at(self, theta):
        """The tabular MDP of one known θ (for clairvoyant value iteration and tests).

        Args:
            theta: shape (N,), a point of the domain.

        Returns:
            a :class:`~hybridsa.models.mdp.TabularMDP` with ``T[s, a, s2] = T(s, a, s2)(θ)``
            (rounding clipped to [0, 1] and rows renormalised), the same rewards (outcome
            rewards folded in as expectations), terminals and legal actions.
        """
        from hybridsa.models.mdp import TabularMDP

        S, A = self.num_states, self.num_actions
        T, R = np.zeros((S, A, S)), self.R.copy()
        legal = np.zeros((S, A), dtype=bool)
        th = [float(v) for v in theta]
        for s, a in self.rows:
            legal[s, a] = True
            for s2, p in self.outcome_probs(s, a, th).items():
                T[s, a, s2] += max(p, 0.0)
            T[s, a] /= T[s, a].sum()
            for s2 in self.rows[(s, a)]:
                R[s, a] += self.outcome_rewards.get((s, a, s2), 0.0) * T[s, a, s2]
        for s in np.flatnonzero(self.terminal):
            T[s, :, s] = 1.0
        return TabularMDP(T, R, self.discount, terminal=self.terminal, legal=legal | self.terminal[:, None])

    # ----- beliefs -----
    def likelihood(self, s: int, a: int, s2: int, o=None) -> Poly:
        """The outcome polynomial ``T(s, a, s2)(θ)`` (zero polynomial if ``s2`` cannot follow)."""
        row = self.rows.get((s, a))
        if row is None:
            raise ModelError(f"action {a} is not available in state {s}")
        p = row.get(s2)
        return p if p is not None else BernsteinPoly.constant(0.0, self.domain, self.dim)

    def particle_likelihood(self, s: int, a: int, s2: int, o, thetas: np.ndarray) -> np.ndarray:
        """Vectorised ``T(s, a, s2)(θ_m)``: thetas (M, N) -> (M,), compiled from the lowered rows' monomial terms.

        Why not the Bernstein polynomial (:meth:`particle_likelihood_reference`, the same polynomial in another
        basis): evaluating it costs numpy's per-call overhead several times per update, most of a 500-particle
        BAMCP-PF update; tests/models/test_hppmdp_particle_likelihood.py holds the two to 1e-12.
        """
        if s2 not in self.rows.get((s, a), {}):
            return np.zeros(len(thetas))
        L = per_model(self, "lowered", self.lower)
        out = np.empty(len(thetas))
        transition_likelihood(
            L.row_start,
            L.row_const,
            L.out_s2,
            L.out_cum,
            L.out_term_start,
            L.term_coef,
            L.term_fac_start,
            L.fac_var,
            L.fac_pow,
            int(s) * L.num_actions + int(a),
            int(s2),
            np.ascontiguousarray(thetas, dtype=np.float64),
            out,
        )
        return out

    def particle_likelihood_reference(self, s: int, a: int, s2: int, o, thetas: np.ndarray) -> np.ndarray:
        """:meth:`particle_likelihood` through the Bernstein polynomial ``T(s, a, s2)`` (the Python reference)."""
        p = self.rows.get((s, a), {}).get(s2)
        if p is None:
            return np.zeros(len(thetas))
        return np.asarray(p(thetas), dtype=float)

    def exact_belief(self) -> PolynomialBelief:
        """The prior as an exact PolynomialBelief bound to this model (BAMCP / HP²)."""
        return PolynomialBelief(
            self.domain,
            self.dim,
            density=self.prior_density,
            likelihood=self.likelihood,
            degree_cap=self.degree_cap,
            groups=self.groups,
            reduce_method=self.reduce_method,
            reduce_every=getattr(self, "reduce_every", None),
            reduce_to=getattr(self, "reduce_to", None),
        )

    def particle_belief(self, kind: str, num_particles: int, seed: int, **kwargs: Any):
        """BAMCP-G (``kind="weighted"``) or BAMCP-PF (``kind="filter"``) particles from the prior."""
        prior = self.exact_belief()

        def sampler(rng, m):
            return prior.sample(rng, m)

        if kind == "weighted":
            return WeightedParticles(
                self.particle_likelihood, prior_sampler=sampler, num_particles=num_particles, seed=seed, **kwargs
            )
        if kind == "filter":
            return ParticleFilter(
                self.particle_likelihood,
                prior_sampler=sampler,
                num_particles=num_particles,
                seed=seed,
                domain=self.domain,
                **kwargs,
            )
        raise ValueError(f"particle belief kind must be 'weighted' or 'filter', got {kind!r}")

    # ----- explicit model (exact solver) -----
    def predictive(self, s: int, a: int, belief) -> list[tuple[int, int, float]]:
        """``[(s2, s2, E_b[T(s, a, s2)])]`` for outcomes of positive posterior-predictive mass."""
        out = []
        for s2, p in self.rows[(s, a)].items():
            prob = float(belief.expected(p))
            if prob > 1e-15:
                out.append((s2, s2, prob))
        return out

    def expected_reward(self, s: int, a: int, belief) -> float:
        r = float(self.R[s, a])
        if self.outcome_rewards:
            for s2, p in self.rows[(s, a)].items():
                extra = self.outcome_rewards.get((s, a, s2))
                if extra:
                    r += extra * float(belief.expected(p))
        return r


def particle_belief(problem, kind: str, num_particles: int, seed: int = 0, **kwargs):
    """Hydra factory for ``PlannerConfig.belief``: particles over θ for ``problem.model``.

    The eval runner passes a per-episode ``seed``, so each episode's particle set is an
    independent, reproducible draw from the prior (BAMCP-G then keeps it fixed for the episode).
    """
    return problem.model.particle_belief(kind, num_particles, seed=seed, **kwargs)
