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
    def from_layers(cls, W: list, b: list, Wh: np.ndarray, bh: np.ndarray, relu: bool, loc: float,
                    scale: float) -> LoweredNet:
        """From per-layer weights ``W[l] (in, H)``, biases ``b[l] (H,)`` and the stacked heads
        ``Wh (H, 1 + A)``, ``bh (1 + A,)`` (the layout of ``hybridsa.learn.nets.NumpyNet``).

        Raises:
            ValueError: no layers, unequal hidden widths, or inconsistent head shapes.
        """
        if not W or len(W) != len(b):
            raise ValueError(f"a lowered net needs >= 1 layer and one bias per layer, got {len(W)} and {len(b)}")
        H = W[0].shape[1]
        if any(w.shape[1] != H for w in W) or any(w.shape != (H, H) for w in W[1:]) or Wh.shape[0] != H \
                or bh.shape != (Wh.shape[1],):
            raise ValueError("a lowered net needs hidden layers of one width H and heads of shape (H, 1 + A): got "
                             f"{[w.shape for w in W]}, heads {Wh.shape}, {bh.shape}")
        def f64(v):
            return np.ascontiguousarray(v, dtype=np.float64)

        Wm = f64(np.stack(W[1:])) if len(W) > 1 else np.zeros((0, H, H))
        return cls(f64(W[0]), Wm, f64(np.stack(b)), f64(Wh), f64(bh), bool(relu), float(loc), float(scale))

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
    for j in range(Wh.shape[1]):
        out[j] = bh[j]
    for i in range(H):
        f = h[i]
        if f != 0.0:
            for j in range(Wh.shape[1]):
                out[j] += f * Wh[i, j]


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


def forward(net: LoweredNet, feat: np.ndarray) -> tuple[float, np.ndarray]:
    """``(value in reward units, logits (A,))`` of one feature vector ``feat (D,)`` (tests, the root)."""
    feat = np.ascontiguousarray(feat, dtype=np.float64)
    if feat.shape != (net.in_size,):
        raise ValueError(f"features must have shape ({net.in_size},), got {feat.shape}")
    H = net.W1.shape[1]
    out = np.empty(net.Wh.shape[1])
    net_forward(net.W1, net.Wm, net.B, net.Wh, net.bh, net.relu, feat, np.empty(H), np.empty(H), out)
    return float(out[0]) * net.scale + net.loc, out[1:].copy()
