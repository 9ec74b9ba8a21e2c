"""One robot's bid search (seed Ch.7 §5.2, :class:`~hybridsa.planners.search.bidding.BonusModel`), compiled.

What the bonus depends on.  ``BonusModel.bonus(hist, s, a)`` is ``var(θ|h) - E[var(θ|h, a, s')]``
for the root posterior conditioned on ``hist``, the human outcomes ``(s, a, s')`` met *inside*
the search.  A search lasts at most ``horizon`` steps (1 for navigation, 2 for the sequential
tasks), so its states ``(s, steps, hist)`` form a tree of depth ``horizon`` that is enumerated at
each bid: at most ``1 + B + B^2`` states for B outcomes per step (21 for the sequential tasks,
17 for grid navigation at horizon 1).  Each state's rows carry:

* the robot's outcome probabilities (constant for robot actions, θ-polynomials for the human's),
  as in HPPMDP.lower();
* per outcome the weight ``(1 - α) r(s, a, s')`` and at the horizon ``V_i(s')``, per row the bonus
  ``α · bonus(hist, s, a)`` (human rows; 0 otherwise), both computed here in Python with the
  BonusModel's own cached posteriors, so the numbers are the Python search's;
* the kernel's step, given a :class:`RowBonus`, adds the bonus to the θ-expected sum of
  the weights (``expected_rewards``) or to the sampled outcome's weight.

The autonomy rollout becomes a policy table over the enumerated states.  A horizon whose tree
exceeds ``MAX_STATES`` is refused (:func:`lower_bid_search` returns None) and the Python
search runs.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from hybridsa.models.lowered import build_lowered
from hybridsa.planners.search.compiled.planner import CompiledMCTS
from hybridsa.planners.search.policy_table import PolicyTableRollout

#: The largest enumerated search tree (states) that is lowered; beyond it the Python search runs.
MAX_STATES = 20_000


class RowBonus(NamedTuple):
    """Rewards of a row beyond its outcome's, for the kernel's step (hybridsa/planners/search/compiled/kernel.py).

    The bidding system's search model (:class:`hybridsa.planners.search.bidding.BonusModel`) rewards a step with
    ``(1 - α) Σ_s' T_θ(s, a, s') r(s, a, s')`` (the θ-conditional expected reward), plus the variance bonus of a
    human action, plus at the horizon ``Σ_s' T_θ(s, a, s') V_i(s')``.  With ``expected`` the reward of row ``r`` is
    ``row_bonus[r] + Σ_k P_θ(k) out_reward[k]`` over the row's outcomes, else ``row_bonus[r] + out_reward[k]`` of
    the sampled outcome; ``out_reward[k]`` holds the outcome's ``(1 - α) r``.  A horizon row (``row_horizon``) adds
    ``Σ_k P_θ(k) out_v[k]`` (or ``out_v`` of the sampled k) only when the *sampled* outcome is not final
    (``out_gate``), as BonusModel.step does, so that the two back ends agree (docs/compiled.md).

    Shapes (R rows, K outcomes): row_bonus (R,) float64, row_horizon (R,) bool, out_v (K,) float64, out_gate (K,)
    bool; expected: bool.
    """

    row_bonus: np.ndarray
    row_horizon: np.ndarray
    out_v: np.ndarray
    out_gate: np.ndarray
    expected: bool


class BidSearch:
    """The lowered search states of one bid: a model object CompiledMCTS can run.

    Attributes:
        lowered: the LoweredModel (family "bid", hidden "theta"); state 0 is the root.
        keys: (n,) the BonusModel search states ``(s, steps, hist)`` of the ids.
        row_bonus: (S * A,) float64, ``α · bonus`` per row.
        route: (n,) int64 autonomy-rollout actions per id.
        row_horizon: (S * A,) bool, the row's step is the horizon's (it collects V_i).
        out_v / out_gate: (K,) float64 ``V_i(s')`` and bool "s' is not final" per outcome of a
            horizon row (RowBonus says how they enter the reward).
    """

    def __init__(self, lowered, keys, row_bonus, route, row_horizon, out_v, out_gate):
        self.lowered, self.keys, self.row_bonus, self.route = lowered, keys, row_bonus, route
        self.row_horizon, self.out_v, self.out_gate = row_horizon, out_v, out_gate
        self.num_states, self.terminal = lowered.num_states, lowered.terminal
        self._ids = {k: i for i, k in enumerate(keys)}

    def lower(self):
        return self.lowered

    def actions(self, i: int):
        L = self.lowered
        return tuple(L.legal[i, : L.legal_count[i]].tolist())

    def id_of(self, key) -> int:
        return self._ids[key]


def lower_bid_search(bm, s0: int, route=None, max_states: int = MAX_STATES) -> BidSearch | None:
    """Enumerate ``bm``'s search states from ``(s0, 0, ())`` up to its horizon (see the module docstring).

    Args:
        bm: a BonusModel whose ``set_root`` was called with this bid's belief.
        s0: the robot's state.
        route: (S_robot,) autonomy actions per robot state (None: random rollouts).
        max_states: refuse (return None) past this many search states.
    """
    m = bm.robot.model
    A, H, alpha, human = m.num_actions, bm.horizon, bm.alpha, bm._human
    V = bm._V
    keys = [(int(s0), 0, ())]
    ids = {keys[0]: 0}
    rows: dict[tuple[int, int], list] = {}
    bonus: dict[tuple[int, int], float] = {}
    horizon_vals: dict[tuple[int, int], list | None] = {}
    i = 0
    while i < len(keys):
        s, d, hist = keys[i]
        if not m.is_terminal(s) and d < H:
            for a in m.actions(s):
                outs, cum = m._fast[(s, a)]
                if cum is not None:
                    probs = [float(p) for p in np.diff(cum, prepend=0.0)]
                else:
                    probs = [tuple(t) if t else ((0.0, ()),) for t in m._terms[(s, a)]]
                hum = a >= human
                out, vals = [], []
                for (s2, rr, done), p in zip(outs, probs):
                    last = not done and d + 1 >= H
                    key = (s2, d + 1, hist + ((s, a, s2),) if hum else hist)
                    j = ids.get(key)
                    if j is None:
                        if len(keys) >= max_states:
                            return None
                        j = ids[key] = len(keys)
                        keys.append(key)
                    out.append((j, 0, j, (1.0 - alpha) * rr, bool(done or last), p))
                    vals.append((V[s2], not done))
                rows[(i, a)] = out
                horizon_vals[(i, a)] = vals if d + 1 >= H else None
                if hum and alpha:
                    bonus[(i, a)] = alpha * bm.bonus(hist, s, a)
        i += 1
    n = len(keys)
    flat = [None] * (n * A)
    row_bonus = np.zeros(n * A)
    for (i, a), out in rows.items():
        flat[i * A + a] = out
        row_bonus[i * A + a] = bonus.get((i, a), 0.0)
    actions = [m.actions(k[0]) for k in keys]
    terminal = np.array([not any((i, a) in rows for a in actions[i]) for i in range(n)])
    lowered = build_lowered("bid", "theta", n, 1, A, n, m.dim, m.discount, actions, terminal, flat)
    K = len(lowered.out_s2)
    row_horizon = np.zeros(n * A, dtype=bool)
    out_v, out_gate = np.zeros(K), np.zeros(K, dtype=bool)
    for (i, a), vals in horizon_vals.items():
        if vals is not None:
            r = i * A + a
            row_horizon[r] = True
            lo = lowered.row_start[r]
            for k, (v, gate) in enumerate(vals):
                out_v[lo + k], out_gate[lo + k] = v, gate
    table = np.array([route[k[0]] if route is not None else 0 for k in keys], dtype=np.int64)
    return BidSearch(lowered, keys, row_bonus, table, row_horizon, out_v, out_gate)


class CompiledBidSearch(CompiledMCTS):
    """CompiledMCTS over a :class:`BidSearch`: the one kernel with the rows' bonus (θ-expected rewards).

    Args:
        search: the lowered bid search.
        settings: the engine settings of the robot's search.
        expected_rewards: the BonusModel's ``expected_rewards``.
        autonomy_rollout: roll out ``search.route`` (else uniformly random actions).
    """

    def __init__(self, search: BidSearch, settings, expected_rewards: bool = True, autonomy_rollout: bool = True):
        ev = PolicyTableRollout(search.route) if autonomy_rollout else None
        super().__init__(search, settings, evaluator=ev, capacity=256)
        self._bonus = RowBonus(
            search.row_bonus, search.row_horizon, search.out_v, search.out_gate, bool(expected_rewards)
        )

    def _kernel_extras(self) -> tuple:
        """``(bonus, None)``: the kernel's step adds the rows' bonus and θ-expected rewards (kernel.py)."""
        return self._bonus, None
