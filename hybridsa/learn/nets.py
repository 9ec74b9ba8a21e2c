"""Small MLPs with a value head and a policy head over the domain's actions (sized for a 2-core CPU).

The torch module trains; :class:`NumpyNet` runs the same weights in numpy for single inputs inside
the search, where a torch call costs ~25 µs and the numpy forward ~5 µs (measured with a 2x64
hidden MLP and D=21 on this machine; batches of 256 cost ~0.2 µs per row in either).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import torch
from torch import nn

from hybridsa.runs.validate import rule

NEG = -1e9  # masked logit: exp() underflows to 0 without the NaNs that -inf gives in softmax/CE


@dataclass
class NetConfig:
    """Attributes (conf/net/*.yaml):
    hidden: width of each hidden layer.
    layers: number of hidden layers (>= 1).
    activation: "relu" or "tanh".
    """

    hidden: int = field(default=64, metadata=rule(ge=1))
    layers: int = field(default=2, metadata=rule(ge=1))
    activation: str = field(default="relu", metadata=rule(choices=("relu", "tanh")))

    def __post_init__(self):
        if self.hidden < 1 or self.layers < 1:
            raise ValueError(f"NetConfig needs hidden >= 1 and layers >= 1, got {self.hidden}, {self.layers}")
        if self.activation not in ("relu", "tanh"):
            raise ValueError(f"NetConfig.activation must be 'relu' or 'tanh', got {self.activation!r}")


class BeliefNet(nn.Module):
    """Trunk MLP -> value (scalar, in normalised units) and policy logits (A,).

    The value head predicts ``(V - value_loc) / value_scale``; :meth:`value` undoes it.  The two
    buffers are fixed from the first targets so that a loss of 1 means one standard deviation of
    the returns, whatever the domain's reward scale.

    Args:
        in_size: D, the feature size.
        num_actions: A.
        cfg: a :class:`NetConfig`.
    """

    def __init__(self, in_size: int, num_actions: int, cfg: NetConfig | None = None):
        super().__init__()
        cfg = cfg or NetConfig()
        act = nn.ReLU if cfg.activation == "relu" else nn.Tanh
        layers, d = [], in_size
        for _ in range(cfg.layers):
            layers += [nn.Linear(d, cfg.hidden), act()]
            d = cfg.hidden
        self.trunk = nn.Sequential(*layers)
        self.value_head = nn.Linear(d, 1)
        self.policy_head = nn.Linear(d, num_actions)
        self.in_size, self.num_actions, self.cfg = in_size, num_actions, cfg
        self.register_buffer("value_loc", torch.zeros(()))
        self.register_buffer("value_scale", torch.ones(()))

    def forward(self, x: torch.Tensor, mask: torch.Tensor | None = None) -> tuple[torch.Tensor, torch.Tensor]:
        """Args:
            x: (B, D) features.
            mask: optional (B, A) bool, True where the action is legal.

        Returns:
            ``(value_normalised (B,), logits (B, A))`` with illegal logits set to -1e9.
        """
        h = self.trunk(x)
        logits = self.policy_head(h)
        if mask is not None:
            logits = logits.masked_fill(~mask, NEG)
        return self.value_head(h).squeeze(-1), logits

    def value(self, x: torch.Tensor) -> torch.Tensor:
        """(B,) values in reward units."""
        return self(x)[0] * self.value_scale + self.value_loc

    def set_value_normalisation(self, values: torch.Tensor) -> None:
        """Fix loc/scale from the targets (scale floored at 1e-3 for constant targets)."""
        self.value_loc.fill_(float(values.mean()))
        self.value_scale.fill_(max(float(values.std()) if values.numel() > 1 else 1.0, 1e-3))


class NumpyNet:
    """The forward pass of a :class:`BeliefNet` in numpy float64, for single inputs in the search.

    Args:
        net: the trained module (weights are copied).
    """

    def __init__(self, net: BeliefNet):
        lin = [m for m in net.trunk if isinstance(m, nn.Linear)]
        self.W = [m.weight.detach().double().numpy().T.copy() for m in lin]
        self.b = [m.bias.detach().double().numpy().copy() for m in lin]
        # The two heads as one matrix: one matmul gives [value, logits...].
        self.Wh = np.concatenate(
            [net.value_head.weight.detach().double().numpy(), net.policy_head.weight.detach().double().numpy()]
        ).T.copy()
        self.bh = np.concatenate(
            [net.value_head.bias.detach().double().numpy(), net.policy_head.bias.detach().double().numpy()]
        )
        self.relu = net.cfg.activation == "relu"
        self.loc, self.scale = float(net.value_loc), float(net.value_scale)
        self.in_size, self.num_actions = net.in_size, net.num_actions

    def __call__(self, x: np.ndarray) -> tuple[float, np.ndarray]:
        """Args:
            x: (D,) features.

        Returns:
            ``(value in reward units, logits (A,))``.
        """
        h = x
        for W, b in zip(self.W, self.b):
            h = h @ W
            h += b
            if self.relu:
                np.maximum(h, 0.0, out=h)
            else:
                np.tanh(h, out=h)
        out = h @ self.Wh
        out += self.bh
        return float(out[0]) * self.scale + self.loc, out[1:]

    def batch(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(N, D) -> (values (N,), logits (N, A))."""
        return self.heads_from_first(np.asarray(X, dtype=float) @ self.W[0] + self.b[0])

    def heads_from_first(self, h: np.ndarray, logits: bool = True) -> tuple[np.ndarray, np.ndarray | None]:
        """The rest of :meth:`batch` from the first layer's pre-activation ``h`` (N, H): ``(values (N,), logits
        (N, A))``, logits None when not asked (the value head alone is one matrix-vector product).

        Why a separate entry: the frozen-belief table (hybridsa/learn/root_leaf.py) caches the part of the
        first layer that does not depend on the belief and adds the belief's part per search.
        """
        act = (lambda z: np.maximum(z, 0.0)) if self.relu else np.tanh
        h = act(h)
        for W, b in zip(self.W[1:], self.b[1:]):
            h = act(h @ W + b)
        if not logits:
            return (h @ self.Wh[:, 0] + self.bh[0]) * self.scale + self.loc, None
        out = h @ self.Wh + self.bh
        return out[:, 0] * self.scale + self.loc, out[:, 1:]


def masked_softmax(logits: np.ndarray, legal) -> np.ndarray:
    """Probabilities over the legal indices ``legal`` of ``logits`` (A,), shape (len(legal),)."""
    z = logits[list(legal)]
    z = np.exp(z - z.max())
    return z / z.sum()
