"""The guide network's forward pass and feature vector, compiled (guided search in the kernel).

A :class:`LoweredNet` is the MLP of ``hybridsa.learn.nets.BeliefNet`` as float64 arrays: every
hidden layer has the same width H, so the weights fit four fixed-rank arrays whatever the depth.
A :class:`LoweredFeatures` is the layout of ``hybridsa.learn.features.FeatureEncoder`` for a
categorical belief over X hidden indices::

    [state (S_f), belief probabilities (X), k / K (1), one-hot of k (K + 1)],  k = clip(togo, 0, K)

with the state part tabulated per observable state (``state_table[s]``, the encoder's own
``state_part``), so the kernel needs no Python to build it.

Shapes (D features, H hidden width, L hidden layers, A actions):

============  =================  ==========================================================
field         shape              meaning
============  =================  ==========================================================
W1            (D, H)             first layer, ``h = x @ W1 + B[0]``
Wm            (L - 1, H, H)      later hidden layers
B             (L, H)             hidden biases
Wh            (H, 1 + A)         both heads: column 0 the value, columns 1.. the logits
bh            (1 + A,)           head biases
relu          bool               ReLU, else tanh
loc, scale    float              value de-normalisation: ``V = out[0] * scale + loc``
state_table   (S, S_f)           state features of every observable state
max_togo      int                K of the steps-to-go one-hot
============  =================  ==========================================================
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from hybridsa.beliefs.particles import particle_summary


class LoweredNet(NamedTuple):
    W1: np.ndarray
    Wm: np.ndarray
    B: np.ndarray
    Wh: np.ndarray
    bh: np.ndarray
    relu: bool
    loc: float
    scale: float

    @classmethod
    def from_layers(
        cls, W: list, b: list, Wh: np.ndarray, bh: np.ndarray, relu: bool, loc: float, scale: float
    ) -> LoweredNet:
        """From per-layer weights ``W[l] (in, H)``, biases ``b[l] (H,)`` and the stacked heads
        ``Wh (H, 1 + A)``, ``bh (1 + A,)`` (the layout of ``hybridsa.learn.nets.NumpyNet``).

        Raises:
            ValueError: no layers, unequal hidden widths, or inconsistent head shapes.
        """
        if not W or len(W) != len(b):
            raise ValueError(f"a lowered net needs >= 1 layer and one bias per layer, got {len(W)} and {len(b)}")
        H = W[0].shape[1]
        if (
            any(w.shape[1] != H for w in W)
            or any(w.shape != (H, H) for w in W[1:])
            or Wh.shape[0] != H
            or bh.shape != (Wh.shape[1],)
        ):
            raise ValueError(
                "a lowered net needs hidden layers of one width H and heads of shape (H, 1 + A): got "
                f"{[w.shape for w in W]}, heads {Wh.shape}, {bh.shape}"
            )

        def f64(v):
            return np.ascontiguousarray(v, dtype=np.float64)

        Wm = f64(np.stack(W[1:])) if len(W) > 1 else np.zeros((0, H, H))
        return cls(f64(W[0]), Wm, f64(np.stack(b)), f64(Wh), f64(bh), bool(relu), float(loc), float(scale))

    @classmethod
    def of(cls, net) -> LoweredNet:
        """The lowered form of a ``hybridsa.learn.nets.NumpyNet`` (its ``W, b, Wh, bh, relu, loc, scale``)."""
        return cls.from_layers(net.W, net.b, net.Wh, net.bh, net.relu, net.loc, net.scale)

    @property
    def in_size(self) -> int:
        return self.W1.shape[0]

    @property
    def num_actions(self) -> int:
        return self.Wh.shape[1] - 1


class LoweredFeatures(NamedTuple):
    state_table: np.ndarray
    max_togo: int
    #: a goal problem's net: every node is asked with the root's steps to go (Guide.togo says why)
    fixed_togo: bool = False

    def size(self, num_hidden: int) -> int:
        """D for a belief over ``num_hidden`` indices."""
        return self.state_table.shape[1] + num_hidden + 2 + self.max_togo


@njit(cache=True)
def build_features(state_table, max_togo, s, b, togo, feat):
    """Write the feature vector of ``(s, b (X,), togo)`` into ``feat (D,)`` (module docstring)."""
    sf = state_table.shape[1]
    X = b.shape[0]
    for i in range(sf):
        feat[i] = state_table[s, i]
    for i in range(X):
        feat[sf + i] = b[i]
    k = min(max(togo, 0), max_togo)
    base = sf + X
    feat[base] = k / max_togo
    for i in range(max_togo + 1):
        feat[base + 1 + i] = 0.0
    feat[base + 1 + k] = 1.0


@njit(cache=True)
def net_forward(W1, Wm, B, Wh, bh, relu, feat, h, h2, out):
    """``out (1 + A,) = heads(trunk(feat (D,)))`` in normalised units; ``h``, ``h2`` (H,) scratch.

    Zero features are skipped: adding ``0 * w`` changes no sum, and the one-hot parts are mostly
    zeros.  Row-major loops over the output index let LLVM vectorise the inner loop.
    """
    D, H = W1.shape
    for j in range(H):
        h[j] = B[0, j]
    for i in range(D):
        f = feat[i]
        if f != 0.0:
            for j in range(H):
                h[j] += f * W1[i, j]
    trunk_from_first(Wm, B, relu, h, h2)
    heads(Wh, bh, h, out, Wh.shape[1])


@njit(cache=True)
def trunk_from_first(Wm, B, relu, h, h2):
    """The hidden layers from the first layer's pre-activation, in place: ``h (H,)`` becomes the last hidden layer."""
    H = h.shape[0]
    for j in range(H):
        h[j] = max(h[j], 0.0) if relu else math.tanh(h[j])
    for layer in range(Wm.shape[0]):
        for j in range(H):
            h2[j] = B[layer + 1, j]
        for i in range(H):
            f = h[i]
            if f != 0.0:
                for j in range(H):
                    h2[j] += f * Wm[layer, i, j]
        for j in range(H):
            h[j] = max(h2[j], 0.0) if relu else math.tanh(h2[j])


@njit(cache=True)
def heads(Wh, bh, h, out, n):
    """The first ``n`` head outputs ``out[:n] = h @ Wh[:, :n] + bh[:n]`` (n = 1: the value alone)."""
    for j in range(n):
        out[j] = bh[j]
    for i in range(h.shape[0]):
        f = h[i]
        if f != 0.0:
            for j in range(n):
                out[j] += f * Wh[i, j]


@njit(cache=True)
def frozen_belief_tables(
    first, Wm, B, Wh, bh, relu, loc, scale, rows_s, rows_k, legal, legal_count, mix, values, prior, with_prior
):
    """The frozen-belief leaf's tables from each row's first-layer pre-activation (hybridsa/learn/root_leaf.py).

    Row r is the entry ``(rows_s[r], rows_k[r])``; ``first (R, H)`` its pre-activation (state, belief and
    steps-to-go parts already summed).  Writes ``values[s, k]`` (reward units) and, when ``with_prior``,
    ``prior[s, k, :legal_count[s]]``, the masked policy softmax mixed with ``mix`` uniform (:func:`masked_prior`)
    over ``legal[s]``.  Why compiled: a table is a few hundred rows, where numpy's per-call overhead
    (matrix products, softmax, fancy indexing) cost ~0.7 ms of a 1.4 ms decision.
    """
    R, H = first.shape
    h, h2, out = np.empty(H), np.empty(H), np.empty(Wh.shape[1])
    head = (Wm, B, Wh, bh, relu, loc, scale, mix)
    for r in range(R):
        for j in range(H):
            h[j] = first[r, j]
        write_entry(h, h2, out, head, legal, legal_count, values, prior, rows_s[r], rows_k[r], with_prior)


@njit(cache=True)
def write_entry(h, h2, out, head, legal, legal_count, values, prior, s, k, with_prior):
    """From the first layer's pre-activation ``h (H,)`` (``h2`` scratch, ``out (1 + A,)``): ``values[s, k]`` in
    reward units and, ``with_prior``, ``prior[s, k]``, the masked policy softmax (:func:`masked_prior`).

    ``head`` is ``(Wm, B, Wh, bh, relu, loc, scale, mix)``: the later layers, the heads, the value scale and the
    prior's uniform share."""
    Wm, B, Wh, bh, relu, loc, scale, mix = head
    trunk_from_first(Wm, B, relu, h, h2)
    heads(Wh, bh, h, out, Wh.shape[1] if with_prior else 1)
    values[s, k] = out[0] * scale + loc
    if with_prior:
        masked_prior(out, legal[s], legal_count[s], mix, prior[s, k])


@njit(cache=True)
def masked_prior(out, legal_row, k, mix, prior_row):
    """PUCT prior over the first ``k`` legal actions: ``(1 - mix) softmax(logits[legal]) + mix / k``.

    ``out`` is :func:`net_forward`'s output (logits at ``out[1:]``); writes ``prior_row[:k]``.
    """
    zmax = -np.inf
    for j in range(k):
        zmax = max(zmax, out[1 + legal_row[j]])
    tot = 0.0
    for j in range(k):
        e = math.exp(out[1 + legal_row[j]] - zmax)
        prior_row[j] = e
        tot += e
    for j in range(k):
        p = prior_row[j] / tot
        prior_row[j] = (1.0 - mix) * p + mix / k if mix != 0.0 else p


class LazyNetTable:
    """The frozen-belief leaf's value (and prior) table, each entry computed by the kernel on first read.

    ``values[s, k]`` is the net's value at ``(s, b_root, k)``, NaN until computed (column 0, no steps left,
    is 0); ``prior[s, k, :legal_count[s]]`` its masked policy softmax (a (1, 1, 1) placeholder without a
    prior).  An entry is the net's forward pass from the first-layer pre-activation
    ``SW[s] + KW[k] + hb``: the state part ``SW (S, H)`` and the steps-to-go part ``KW (K, H)`` are fixed
    per model and net, the belief part ``hb (H,)`` (first bias included) changes per search:
    :meth:`begin` sets it from the root's belief features ``f (B,)`` as ``b1 + f @ WB``.
    ``written[:nw[0]]`` lists the entries computed (flat ``s * K + k``), so :meth:`begin` resets only
    those: a search writes a few dozen entries of tables of up to millions.

    Args:
        net: the LoweredNet; SW, KW, hb as above; num_actions: A; prior: also keep the prior table;
        mix: share of uniform mass in the prior.
        WB: the first layer's belief rows, shape (B, H) (None: only ``hb`` set directly, no :meth:`begin`).
    """

    def __init__(
        self,
        net: LoweredNet,
        SW: np.ndarray,
        KW: np.ndarray,
        hb: np.ndarray,
        num_actions: int,
        prior: bool,
        mix: float,
        WB: np.ndarray | None = None,
    ):
        S, K = SW.shape[0], KW.shape[0]
        self.net, self.SW, self.KW = net, np.ascontiguousarray(SW, dtype=np.float64), np.ascontiguousarray(KW)
        self.hb = np.ascontiguousarray(hb, dtype=np.float64)
        H = net.W1.shape[1]
        self.WB = np.zeros((0, H)) if WB is None else np.ascontiguousarray(WB, dtype=np.float64)
        if self.WB.shape[1] != H:
            raise ValueError(f"WB must have shape (B, {H}), got {self.WB.shape}")
        self._feat = np.empty(self.WB.shape[0])  # begin_particles' feature scratch
        self.values = np.full((S, K), np.nan)
        self.values[:, 0] = 0.0
        self.prior = np.zeros((S, K, num_actions)) if prior else np.zeros((1, 1, 1))
        self.par = np.array([1.0 if net.relu else 0.0, net.loc, net.scale, float(mix)])
        self.written, self.nw = np.zeros(S * K, dtype=np.int64), np.zeros(1, dtype=np.int64)
        self.scratch = np.zeros((3, max(H, net.Wh.shape[1])))
        self.togo_key = None  # the owner's tag of which steps-to-go inputs KW holds

    @property
    def shape(self) -> tuple:
        return self.values.shape

    def begin(self, features: np.ndarray) -> None:
        """Start a search at a root belief with features ``features (B,)``: forget the computed entries (NaN values,
        zero prior, :func:`forget_entries`), then ``hb = b1 + features @ WB``, in one compiled call (it runs at every
        guided decision)."""
        f = features if features.dtype == np.float64 else features.astype(np.float64)
        if f.shape != (self.WB.shape[0],):
            raise ValueError(f"belief features must have shape ({self.WB.shape[0]},), got {f.shape}")
        begin_search(self.values, self.prior, self.written, self.nw, self.hb, self.net.B[0], self.WB, f)

    def begin_particles(self, particles: np.ndarray, weights: np.ndarray, quantiles: np.ndarray) -> None:
        """:meth:`begin` with the features of a particle belief computed in the same compiled call: the layout
        of ``ParticleBelief.features(quantiles, ess=True)``, ``[mean, std, quantiles (N each), ESS / M]``.

        Args:
            particles: θ, shape (M, N) float64; weights: shape (M,), normalised; quantiles: levels, shape (Q,).

        Why: at ~0.2 ms a decision, the features' and the table's Python calls were a fifth of guided search.
        """
        B = (2 + quantiles.shape[0]) * particles.shape[1] + 1
        if B != self.WB.shape[0]:
            raise ValueError(
                f"particle features of {particles.shape[1]} dimensions and {quantiles.shape[0]} "
                f"quantiles have width {B}, the table's first layer takes {self.WB.shape[0]}"
            )
        if self._feat.shape[0] != B:
            self._feat = np.empty(B)
        begin_search_particles(
            self.values,
            self.prior,
            self.written,
            self.nw,
            self.hb,
            self.net.B[0],
            self.WB,
            particles,
            weights,
            quantiles,
            self._feat,
        )

    def arrays(self) -> tuple:
        """The kernel's tuple (:func:`fill_entry` unpacks it)."""
        n = self.net
        return (self.SW, self.KW, self.hb, n.Wm, n.B, n.Wh, n.bh, self.par, self.written, self.nw, self.scratch)


#: the kernel's placeholder for evaluators without a lazy net table (the same array types)
NO_NET = (
    np.zeros((1, 1)),
    np.zeros((1, 1)),
    np.zeros(1),
    np.zeros((0, 1, 1)),
    np.zeros((1, 1)),
    np.zeros((1, 1)),
    np.zeros(1),
    np.zeros(4),
    np.zeros(1, dtype=np.int64),
    np.zeros(1, dtype=np.int64),
    np.zeros((3, 1)),
)


@njit(cache=True)
def fill_entry(net, values, prior, legal, legal_count, s, k):
    """Compute entry ``(s, k)`` of a :class:`LazyNetTable` (value, and prior when the table has one) in place."""
    SW, KW, hb, Wm, B, Wh, bh, par, written, nw, scratch = net
    H = hb.shape[0]
    h, h2, out = scratch[0, :H], scratch[1, :H], scratch[2]
    for j in range(H):
        h[j] = SW[s, j] + KW[k, j] + hb[j]
    head = (Wm, B, Wh, bh, par[0] != 0.0, par[1], par[2], par[3])
    write_entry(h, h2, out, head, legal, legal_count, values, prior, s, k, prior.shape[0] > 1)
    if nw[0] < written.shape[0]:
        written[nw[0]] = s * values.shape[1] + k
        nw[0] += 1


@njit(cache=True)
def forget_entries(values, prior, written, nw):
    """The computed entries ``written[:nw[0]]`` of a :class:`LazyNetTable` become NaN values and zero priors."""
    K = values.shape[1]
    with_prior = prior.shape[0] > 1
    for r in range(nw[0]):
        s, k = written[r] // K, written[r] % K
        values[s, k] = np.nan
        if with_prior:
            for j in range(prior.shape[2]):
                prior[s, k, j] = 0.0
    nw[0] = 0


@njit(cache=True)
def begin_search(values, prior, written, nw, hb, b1, WB, f):
    """:meth:`LazyNetTable.begin`: :func:`forget_entries`, then ``hb (H,) = b1 (H,) + f (B,) @ WB (B, H)``."""
    forget_entries(values, prior, written, nw)
    heads(WB, b1, f, hb, hb.shape[0])  # the same product as the heads': hb = f @ WB + b1


@njit(cache=True)
def begin_search_particles(values, prior, written, nw, hb, b1, WB, x, w, qs, f):
    """:meth:`LazyNetTable.begin_particles`: ``f`` (B,) becomes the particle features of ``x (M, N)``, ``w (M,)``
    (:func:`~hybridsa.beliefs.particles.particle_summary` with the ESS slot), then :func:`begin_search`."""
    particle_summary(x, w, qs, f)
    begin_search(values, prior, written, nw, hb, b1, WB, f)


def forward(net: LoweredNet, feat: np.ndarray) -> tuple[float, np.ndarray]:
    """``(value in reward units, logits (A,))`` of one feature vector ``feat (D,)`` (tests, the root)."""
    feat = np.ascontiguousarray(feat, dtype=np.float64)
    if feat.shape != (net.in_size,):
        raise ValueError(f"features must have shape ({net.in_size},), got {feat.shape}")
    H = net.W1.shape[1]
    out = np.empty(net.Wh.shape[1])
    net_forward(net.W1, net.Wm, net.B, net.Wh, net.bh, net.relu, feat, np.empty(H), np.empty(H), out)
    return float(out[0]) * net.scale + net.loc, out[1:].copy()
