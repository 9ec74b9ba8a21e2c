"""A particle belief over a categorical hidden index, with POMCP's reinvigoration.

For problems whose exact belief is too large to carry (RockSample(15, 15): 2^15 rock masks per cell),
:class:`StateParticles` keeps ``n`` unweighted particles, hidden indices ``x`` (int64, shape (n,)), as POMCP does
(Silver & Veness 2010).  One real step ``(s, a, s2, o)``:

1. **Propagate and weight** (sequential importance resampling with the *adapted* proposal): each particle ``x`` is
   moved to ``x' ~ P(x' | s, x, a, s2, o)`` and weighted by ``w = P(s2, o | s, x, a)``.  POMCP's "keep the
   particles whose simulated observation matches" is the same filter with 0/1 weights drawn by simulation; where the
   model gives likelihoods the weights are exact and no particle is lost to an unlucky simulated reading.
2. **Resample** ``n - m`` survivors by low-variance (systematic) resampling.
3. **Reinvigorate** ``m = n / 16`` particles (POMCP adds n/16 reinvigorated particles each real step:
   /work/shared/LIBRARIES.md, "Particles and reinvigoration"): candidates from a proposal for the state *before*
   the step are propagated through the step like the particles and accepted with probability ``w`` (exact
   rejection, as ``w <= 1``), so every accepted one is consistent with the latest observation; at most
   ``max_tries * m`` candidates are tried.
4. **Move** (resample-move, Gilks & Berzuini 2001), where the model has ``move_hidden(history, particles, rng)``:
   one MCMC step of every particle that leaves the posterior invariant.  Why: a hidden part that never changes
   (RockSample's rocks) is a static parameter, and a filter of one only ever loses distinct values to resampling;
   on RockSample(7, 8) after 19 real steps, 20,000 particles without it miss the exact rock marginals by up to 20
   standard errors of an independent sample and more, with it their errors spread 1.5 times as wide as an
   independent sample's (measured over 20 seeds; tests/beliefs/test_state_particles.py).

**Deprivation**: when every particle has ``w = 0`` the belief refills all ``n`` from the proposal in the same way
(with ``invariant=False``, see below), instead of raising; when not even the proposal finds a consistent state (an
observation the model rules out everywhere) it keeps the particles it had and skips the observation.  Both are
counted: ``deprivations`` (updates where every particle was inconsistent) and ``reinvigorations`` (fresh particles
accepted from the proposal, summed over the updates: n/16 a step when the proposal keeps up, n on a refill).  The
episode harness copies both into the results (hybridsa/runs/episodes.py).

**The model** (``model``) gives the step in one of two ways:

* ``model.propagate_hidden(s, a, s2, o, xs (k,), u (k,)) -> (x2 (k,) int64, w (k,) float)``: a vectorised step of
  the particles, ``x2`` drawn with the uniforms ``u`` (RockSample, hybridsa/domains/rocksample.py); or
* ``model.likelihood(s, a, s2, o)``, the matrix ``L[x, x'] = P(s2, x', o | s, x, a)`` (X, X) that the exact
  :class:`~hybridsa.beliefs.categorical.CategoricalBelief` uses (CSR or dense: OutcomeModel domains such as Tag,
  SparsePOMDP, TabularPOMDP); a compiled loop gathers each particle's row.

**The proposal** ``proposal(history, particles (n,), k, rng, invariant) -> (k,) int64`` returns candidate hidden
states for *before* the latest step: ``history`` is the tuple of real steps ``(s, a, s2, o)`` that ``particles``
have been conditioned on (the latest step is not in it); ``invariant`` asks for a move that leaves the posterior
after ``history`` invariant (normal reinvigoration: the belief then stays unbiased) rather than any plausible state
(deprivation).  Default: the model's ``propose_hidden`` when it has one (RockSample: flip one uncollected rock of
a random particle, POMCP's local move), else the generic fallback: random current particles for the n/16 (moved
through the step again with fresh draws), fresh draws from the prior for a deprivation refill (rejection against
the latest observation makes them consistent with it, not with the rest of the history).  ``proposal="prior"``
draws the n/16 from the prior too (measured on Tag: it pulls the belief toward the prior, see
``_GenericProposal``).

Randomness is explicit: the belief carries an integer entropy; the initial particles come from the stream
``SeedSequence(entropy, spawn_key=(1,))`` and update number ``t`` draws everything from
``SeedSequence(entropy, spawn_key=(0, t))``, so the same seed and the same real steps give the same particles.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
import scipy.sparse as sp
from numba import njit

from hybridsa.beliefs.mixture_table import MixtureTable, categorical_table
from hybridsa.beliefs.particle_kernels import systematic_draw
from hybridsa.types import ModelError

#: POMCP's share of reinvigorated particles per real step (LIBRARIES.md: n/16)
REINVIGORATE_FRACTION = 1.0 / 16.0

Proposal = Callable[[tuple, np.ndarray, int, np.random.Generator, bool], np.ndarray]
PriorSampler = Callable[[np.random.Generator, int], Any]


def _entropy(seed) -> int:
    """An integer entropy from an int, Generator (consumed) or SeedSequence (the idea of particles.py's)."""
    if isinstance(seed, np.random.Generator):
        return int(seed.integers(0, 2**63 - 1))
    if isinstance(seed, np.random.SeedSequence):
        return int(seed.generate_state(2, np.uint64)[0])
    return int(seed)


def _stream(entropy: int, *key: int) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence(entropy, spawn_key=key))


@njit(cache=True)
def propagate_rows(indptr, indices, data, xs, u, x2, w):
    """Step particles through CSR rows ``L[x, x'] = P(s2, x', o | s, x, a)``.

    Args:
        indptr (X + 1,), indices (nnz,), data (nnz,): the CSR arrays of L.
        xs: (k,) int64 particles; u: (k,) uniforms in [0, 1).
        x2: (k,) int64, written: ``x'`` drawn from row ``xs[i]`` in proportion to its entries (``xs[i]`` where the
            row is empty).
        w: (k,) float64, written: the row sums ``P(s2, o | s, x, a)``.
    """
    for i in range(xs.shape[0]):
        x = xs[i]
        lo, hi = indptr[x], indptr[x + 1]
        tot = 0.0
        for j in range(lo, hi):
            tot += data[j]
        w[i] = tot
        if not tot > 0.0:
            x2[i] = x
            continue
        t, c = u[i] * tot, 0.0
        pick = indices[hi - 1]  # round-off: the last entry absorbs u * tot >= the accumulated sum
        for j in range(lo, hi):
            c += data[j]
            if t < c:
                pick = indices[j]
                break
        x2[i] = pick


@njit(cache=True)
def flip_bits(x, free, llr, invariant, rng):
    """A local move on hidden indices that are bit masks: each mask with one random bit of ``free`` flipped.

    Args:
        x: (k,) int64 masks.
        free: (F,) int64 the bits that may flip (F >= 1).
        llr: (B,) float64 per bit, the log posterior odds (set : clear) of a posterior under which the bits are
            independent (RockSample's rocks); used with ``invariant`` only.
        invariant: accept each flip with probability ``min(1, odds ratio)`` (Metropolis-Hastings: the proposal is
            symmetric, so the move leaves that posterior invariant; a rejected flip keeps the mask); else keep
            every flip.  A nan log odds (contradicting exact evidence) never accepts.
        rng: the belief's ``np.random.Generator``.

    Returns:
        (k,) int64, the moved masks.
    """
    out = np.empty_like(x)
    nf = free.shape[0]
    for i in range(x.shape[0]):
        bit = free[min(int(rng.random() * nf), nf - 1)]
        y = x[i] ^ (np.int64(1) << bit)
        if invariant:
            lo = llr[bit] if (y >> bit) & 1 else -llr[bit]
            if not (lo >= 0.0 or rng.random() < math.exp(lo)):  # nan: both comparisons false, rejected
                y = x[i]
        out[i] = y
    return out


class StateParticles:
    """``n`` unweighted particles over the hidden index ``x`` of a categorical-hidden model (module docstring).

    Args:
        model: the hidden model (``propagate_hidden`` or ``likelihood``; ``num_hidden``; optionally
            ``propose_hidden``).
        particles: the initial particles, int shape (n,); or None to draw ``num_particles`` from ``prior_sampler``.
        num_particles: n, when drawing the particles.
        prior_sampler: ``prior_sampler(rng, k) -> k hidden indices`` (the problem's prior); draws the initial
            particles and serves the generic reinvigoration proposal.
        seed: int, Generator or SeedSequence (required: every update draws).
        reinvigorate_fraction: the share of particles replaced from the proposal each step (POMCP: 1/16).
        max_tries: at most ``max_tries * m`` proposal candidates per update for ``m`` fresh particles.
        proposal: ``proposal(history, particles, k, rng, invariant) -> (k,)`` (module docstring); None: the
            model's ``propose_hidden`` if it has one, else the generic one (current particles; the prior on a
            deprivation; needs ``prior_sampler``); ``"prior"``: the generic one drawing from the prior always.
        move: ``move(history, particles (n,), rng) -> (n,)``, an MCMC step leaving the posterior after ``history``
            invariant, run on every particle after each update; True: the model's ``move_hidden`` where it has one;
            False: none (POMCP's filter as published).

    Attributes:
        deprivations: updates where every particle was inconsistent with the observation (then refilled).
        reinvigorations: fresh particles accepted from the proposal, summed over the updates.
        log_evidence: Σ over updates of ``log(mean particle weight)``, the filter's estimate of
            ``log P(observations)`` (a deprived update adds nothing).
        history: the real steps ``(s, a, s2, o)`` conditioned on so far.
    """

    __slots__ = (
        "_entropy",
        "_propagate",
        "_t",
        "_table",
        "_x",
        "deprivations",
        "history",
        "log_evidence",
        "max_tries",
        "model",
        "move",
        "num_hidden",
        "prior_sampler",
        "proposal",
        "reinvigorate_fraction",
        "reinvigorations",
    )

    def __init__(
        self,
        model,
        particles=None,
        *,
        num_particles: int | None = None,
        prior_sampler: PriorSampler | None = None,
        seed: int | np.random.Generator | np.random.SeedSequence = 0,
        reinvigorate_fraction: float = REINVIGORATE_FRACTION,
        max_tries: int = 16,
        proposal: Proposal | str | None = None,
        move: Callable | bool = True,
    ):
        if seed is None:
            raise ValueError("StateParticles needs a seed (every update draws)")
        if not 0.0 <= reinvigorate_fraction < 1.0:
            raise ValueError(f"reinvigorate_fraction must lie in [0, 1), got {reinvigorate_fraction}")
        if max_tries < 1:
            raise ValueError(f"max_tries must be >= 1, got {max_tries}")
        self._entropy = _entropy(seed)
        self.model, self.num_hidden = model, int(model.num_hidden)
        if particles is None:
            if prior_sampler is None or num_particles is None:
                raise ValueError("give particles (n,), or prior_sampler with num_particles")
            if num_particles < 1:
                raise ValueError(f"num_particles must be >= 1, got {num_particles}")
            particles = prior_sampler(_stream(self._entropy, 1), int(num_particles))
        x = np.array(particles, dtype=np.int64).ravel()
        if len(x) == 0 or x.min() < 0 or x.max() >= self.num_hidden:
            raise ValueError(f"particles must be a non-empty vector of hidden indices in 0..{self.num_hidden - 1}")
        if proposal is None:
            proposal = getattr(model, "propose_hidden", None)
        if proposal is None or proposal == "prior":
            proposal = _GenericProposal(prior_sampler, from_prior=proposal == "prior")
        x.setflags(write=False)
        self._x, self.prior_sampler, self.proposal = x, prior_sampler, proposal
        self.reinvigorate_fraction, self.max_tries = float(reinvigorate_fraction), int(max_tries)
        self.move = getattr(model, "move_hidden", None) if move is True else (move or None)
        hook = getattr(model, "propagate_hidden", None)
        self._propagate = hook if hook is not None else _LikelihoodStep(model)
        self.log_evidence, self.deprivations, self.reinvigorations, self._t = 0.0, 0, 0, 0
        self.history: tuple = ()
        self._table = None

    # -- update -------------------------------------------------------------------------------

    def _step(self, s, a, s2, o, xs: np.ndarray, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        """``(x2 (k,), w (k,))`` of particles ``xs`` (k,) through the real step, checked."""
        x2, w = self._propagate(s, a, s2, o, xs, rng.random(len(xs)))
        x2, w = np.asarray(x2, dtype=np.int64), np.asarray(w, dtype=np.float64)
        if x2.shape != xs.shape or w.shape != xs.shape:
            raise ModelError(f"the particle step returned shapes {x2.shape}, {w.shape} for {xs.shape} particles")
        if len(w) and (not np.all(np.isfinite(w)) or w.min() < 0.0 or w.max() > 1.0 + 1e-9):
            raise ModelError(f"the particle step gave weights outside [0, 1] for s={s!r}, a={a!r}, o={o!r}")
        if len(x2) and (x2.min() < 0 or x2.max() >= self.num_hidden):
            raise ModelError(f"the particle step gave hidden indices outside 0..{self.num_hidden - 1}")
        return x2, w

    def _fresh(self, step: tuple, m: int, rng, invariant: bool) -> np.ndarray:
        """Up to ``m`` post-step particles from the proposal, each accepted with probability ``w``.

        Rounds double in size (the acceptance rate is unknown: ~1/2 after a RockSample check, a few per cent for a
        prior draw after Tag's "seen"), with at most ``max_tries * m`` candidates in all.
        """
        s, a, s2, o = step
        got, need, tried, batch, cap = [], m, 0, m, m * self.max_tries
        while need > 0 and tried < cap:
            k = min(batch, cap - tried)
            cand = np.asarray(self.proposal(self.history, self._x, k, rng, invariant), dtype=np.int64)
            if cand.shape != (k,) or cand.min() < 0 or cand.max() >= self.num_hidden:
                raise ModelError(f"the proposal returned {cand.shape} candidates outside 0..{self.num_hidden - 1}")
            c2, cw = self._step(s, a, s2, o, cand, rng)
            ok = c2[rng.random(k) < cw][:need]
            got.append(ok)
            need -= len(ok)
            tried += k
            batch *= 2
        return np.concatenate(got) if got else np.zeros(0, dtype=np.int64)

    def update(self, s, a: int, s2, o=None) -> StateParticles:
        """Condition on the real step ``(s, a, s2, o)``: propagate, weight, resample, reinvigorate (module docstring).

        Never raises ImpossibleObservation: a deprivation refills from the proposal (or, failing that, skips the
        observation: the particles and the history stay as they were) and is counted in ``deprivations``.
        """
        rng = _stream(self._entropy, 0, self._t)
        step = (s, a, s2, o)
        history = (*self.history, step)
        n = len(self._x)
        x2, w = self._step(s, a, s2, o, self._x, rng)
        total = float(w.sum())
        deprived, dz = 0, 0.0
        if total > 0.0:
            fresh = self._fresh(step, int(n * self.reinvigorate_fraction), rng, True)
            keep = systematic_draw(w, n - len(fresh), rng.random())
            new = np.concatenate([x2[keep], fresh])
            dz = math.log(total / n)
        else:
            deprived = 1
            fresh = self._fresh(step, n, rng, False)
            if len(fresh) == n:
                new = fresh
            elif len(fresh):  # copies of the consistent states found, to keep n particles
                new = np.concatenate([fresh, fresh[rng.integers(len(fresh), size=n - len(fresh))]])
            else:  # nothing explains the observation: skip it, keep the particles
                new, history = self._x, self.history
        if new is not self._x and self.move is not None:
            moved = np.asarray(self.move(history, new, rng), dtype=np.int64)
            if moved.shape != new.shape or moved.min() < 0 or moved.max() >= self.num_hidden:
                raise ModelError(f"the move returned {moved.shape} particles outside 0..{self.num_hidden - 1}")
            new = moved
        child = object.__new__(StateParticles)
        for name in self.__slots__:
            setattr(child, name, getattr(self, name))
        if new is not self._x:
            new.setflags(write=False)
        child._x, child._table, child._t, child.history = new, None, self._t + 1, history
        child.log_evidence = self.log_evidence + dz
        child.deprivations = self.deprivations + deprived
        child.reinvigorations = self.reinvigorations + len(fresh)
        return child

    # -- root sampling and statistics ---------------------------------------------------------

    @property
    def particles(self) -> np.ndarray:
        """The hidden indices, int64 shape (n,), read-only."""
        return self._x

    @property
    def num_particles(self) -> int:
        return len(self._x)

    def __len__(self) -> int:
        return self.num_hidden

    def counts(self) -> tuple[np.ndarray, np.ndarray]:
        """``(support (K,), counts (K,))``: the sorted distinct particles and how many of each."""
        return np.unique(self._x, return_counts=True)

    @property
    def probs(self) -> np.ndarray:
        """The empirical distribution over the hidden indices, shape (X,)."""
        return np.bincount(self._x, minlength=self.num_hidden) / len(self._x)

    def sample(self, rng: np.random.Generator, n: int | None = None):
        """One particle (an int) or a list of ``n``, drawn uniformly with replacement (as CategoricalBelief)."""
        if n is None:
            return int(self._x[rng.integers(len(self._x))])
        return self._x[rng.integers(len(self._x), size=n)].tolist()

    def lower_root(self) -> MixtureTable:
        """The particles as a categorical table over their sorted distinct indices, weighted by their counts
        (mixture_table.py; the compiled search checks the largest index, so the support must be sorted).  Cached:
        the belief is immutable and the planner asks once per decision."""
        if self._table is None:
            support, counts = self.counts()
            self._table = categorical_table(counts.astype(np.float64), support)
        return self._table

    def mean(self) -> np.ndarray:
        """The empirical probability vector (the mean of the one-hot encoding), shape (X,)."""
        return self.probs

    def var(self) -> np.ndarray:
        """Per-index Bernoulli variance p(1 - p) of the empirical distribution, shape (X,)."""
        p = self.probs
        return p * (1.0 - p)

    def features(self, spec=None) -> np.ndarray:
        """The empirical probabilities as float32, shape (X,)."""
        return self.probs.astype(np.float32)

    def key(self, decimals: int = 12) -> tuple:
        """A hashable key (support and counts)."""
        support, counts = self.counts()
        return (support.tobytes(), counts.tobytes())

    def __repr__(self) -> str:
        return (
            f"StateParticles(n={len(self._x)}, distinct={len(np.unique(self._x))} of {self.num_hidden}, "
            f"deprivations={self.deprivations}, reinvigorations={self.reinvigorations})"
        )


class _LikelihoodStep:
    """The particle step of a model with ``likelihood(s, a, s2, o) -> L (X, X)``: the rows of L, compiled."""

    def __init__(self, model):
        if getattr(model, "likelihood", None) is None:
            raise ValueError(f"{type(model).__name__} has neither propagate_hidden nor likelihood")
        self.model = model

    def __call__(self, s, a, s2, o, xs, u):
        L = self.model.likelihood(s, a, s2, o)
        L = L.tocsr() if sp.issparse(L) else sp.csr_matrix(np.asarray(L))  # tocsr of a CSR is itself (no copy)
        x2, w = np.empty(len(xs), dtype=np.int64), np.empty(len(xs))
        propagate_rows(L.indptr, L.indices, L.data.astype(np.float64, copy=False), xs, u, x2, w)
        return x2, w


class _GenericProposal:
    """The proposal of a model without ``propose_hidden`` (history unused).

    ``invariant`` (the n/16 of a normal step): ``k`` particles drawn at random from the current ones, which the
    belief then moves through the step with fresh draws and keeps with probability ``w``; the identity is the only
    local move that needs no knowledge of the model, and it leaves the posterior invariant.  A deprivation refill,
    or every call with ``from_prior``: ``k`` fresh draws from the prior.  Why not the prior for the n/16 too: on Tag
    (whose hidden part moves, so the filter keeps its diversity without help) prior draws left the belief 0.29-0.36
    in total variation from the exact one after 30 random steps (5 episodes, n = 4096), against 0.011-0.021 with
    this and 0.006-0.019 with no reinvigoration.
    """

    def __init__(self, prior_sampler: PriorSampler | None, from_prior: bool):
        if prior_sampler is None:
            raise ValueError("the model has no propose_hidden: give a proposal or a prior_sampler")
        self.prior_sampler, self.from_prior = prior_sampler, from_prior

    def __call__(self, history, particles, k, rng, invariant):
        if invariant and not self.from_prior:
            return particles[rng.integers(len(particles), size=k)]
        return np.asarray(self.prior_sampler(rng, k), dtype=np.int64).reshape(k)


def state_particle_belief(
    problem,
    seed: int = 0,
    num_particles: int = 4096,
    reinvigorate_fraction: float = REINVIGORATE_FRACTION,
    max_tries: int = 16,
    move: bool = True,
    proposal: str = "auto",
) -> StateParticles:
    """Hydra factory for ``PlannerConfig.belief`` (conf/belief/particles.yaml): ``num_particles`` draws from the
    problem's prior, bound to ``problem.model``; the eval runner passes a per-episode ``seed``.

    Args:
        move: run the model's ``move_hidden`` after each update where it has one (:class:`StateParticles`).
        proposal: ``"auto"`` (the model's ``propose_hidden``, else the generic proposal) or ``"prior"`` (prior
            draws for every reinvigorated particle).
    """
    if proposal not in ("auto", "prior"):
        raise ValueError(f"proposal must be 'auto' or 'prior', got {proposal!r}")

    def prior(rng, k):
        return problem.prior.sample(rng, k)

    return StateParticles(
        problem.model,
        num_particles=num_particles,
        prior_sampler=prior,
        seed=seed,
        reinvigorate_fraction=reinvigorate_fraction,
        max_tries=max_tries,
        move=move,
        proposal=None if proposal == "auto" else "prior",
    )
