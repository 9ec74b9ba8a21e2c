"""Lowering of the K-robot joint model (:class:`~hybridsa.models.multirobot.JointSAModel`) to arrays.

The joint model lowers by enumeration into the one :class:`~hybridsa.models.lowered.LoweredModel`
format (family "joint", hidden "theta"), so the compiled kernel runs it unchanged:

* a joint state ``(s_1, ..., s_K)`` is the flat index ``ravel_multi_index(s, (S_1, ..., S_K))``
  (robot K's local state varies fastest); every combination of local states is a state, so any
  state can be a root;
* the legal joint actions of a state are listed in :class:`~hybridsa.models.multirobot.JointActions`'
  order (nobody first, then the human to robot 0, 1, ...; robot choices with robot 0 outermost),
  so the two engines break ties alike;
* a row ``(s, a)`` has the product of the robots' local outcomes (robot 0's outcome outermost);
  a finished robot contributes its own state with probability 1 and reward 0.  Only the robot
  that gets the human has θ-polynomial probabilities; the row's probability of an outcome is
  that robot's local polynomial times the other robots' constants, so a row without the human is
  a constant row (cumulative probabilities) and a row with it has exactly the human robot's terms;
* the observation id is the next state's index (the Python model's ``o`` is the next joint state).

The arrays grow as ``prod_i S_i`` times the legal actions: the sequential tasks (2-3 robots, at
most 10 648 states) and the fixed-path navigation (4 robots, 83 521 states) fit; the grid
navigation with 4 robots (1.2e8 states, 1280 actions) does not.  :func:`estimate_joint_lowering`
counts rows and outcomes without building them, and :func:`lower_joint` refuses a model whose
arrays would exceed ``max_bytes`` with a :class:`~hybridsa.types.ModelError` naming the sizes;
the planner factory then runs the Python engine (``PlanResult.info["engine"] == "python"``).

Building is vectorised over joint states: one pass per (human robot, choice combination,
outcome combination), each over arrays of length ``prod_i S_i``.
"""

from __future__ import annotations

import itertools
import os
from dataclasses import dataclass

import numpy as np

from hybridsa.models.lowered import LoweredModel
from hybridsa.types import ModelError

#: Default cap on the lowered arrays (bytes); ``HYBRIDSA_JOINT_LOWER_MAX_BYTES`` overrides it.
MAX_BYTES = int(os.environ.get("HYBRIDSA_JOINT_LOWER_MAX_BYTES", str(512 * 2**20)))
#: Bytes per row (row_start int64 + row_const bool), per outcome (s2, x2, o, term start int64;
#: reward, cum float64; done bool), per term (coef float64, factor start int64) and per factor.
_ROW_B, _OUT_B, _TERM_B, _FAC_B = 9, 49, 16, 16
#: Peak working memory of the build relative to its result (the sort and the per-pass arrays).
_BUILD_FACTOR = 3


@dataclass(frozen=True)
class JointSize:
    """What :func:`lower_joint` would build: ``bytes`` is the lowered arrays' size (the build
    peaks at about ``_BUILD_FACTOR`` times that)."""

    states: int
    actions: int
    legal_pairs: int
    outcomes: int
    terms: int
    factors: int

    @property
    def bytes(self) -> int:
        return (
            _ROW_B * self.states * self.actions
            + 8 * (self.states * self.actions + self.states)
            + _OUT_B * self.outcomes
            + _TERM_B * self.terms
            + _FAC_B * self.factors
        )


class _Robot:
    """One robot's local tables, padded: choices per state and outcomes per (state, local action)."""

    def __init__(self, robot):
        m = robot.model
        S, A = robot.num_states, m.num_actions
        self.S, self.num_auto = S, robot.num_auto
        self.terminal = np.asarray(m.terminal, dtype=bool)
        auto = [tuple(sorted(robot.auto_actions(s))) or (0,) for s in range(S)]
        human = [tuple(a - robot.num_auto for a in robot.human_actions(s)) for s in range(S)]
        self.auto_n, self.auto_ch = _pad(auto)
        self.human_n, self.human_ch = _pad(human)
        M = max([len(row) for row in m.rows.values()] + [1])
        self.M = M
        self.cnt = np.zeros((S, A), dtype=np.int64)
        self.s2 = np.zeros((S, A, M), dtype=np.int64)
        self.rew = np.zeros((S, A, M))
        self.p = np.zeros((S, A, M))  # the constant probability (NaN where it depends on θ)
        self.const = np.ones((S, A), dtype=bool)
        self.tstart = np.zeros((S, A, M), dtype=np.int64)  # local monomial terms of each outcome
        self.tcount = np.zeros((S, A, M), dtype=np.int64)
        self.fcount = np.zeros((S, A, M), dtype=np.int64)  # factors over the outcome's terms
        coef, nfac, fvar, fpow = [], [], [], []
        for (s, a), (outs, cum) in m._fast.items():
            terms = m._terms[(s, a)]
            self.cnt[s, a] = len(outs)
            self.const[s, a] = cum is not None
            probs = np.diff(cum, prepend=0.0) if cum is not None else [np.nan] * len(outs)
            for k, ((s2, r, _), t, p) in enumerate(zip(outs, terms, probs)):
                self.s2[s, a, k], self.rew[s, a, k], self.p[s, a, k] = s2, r, p
                t = t or ((0.0, ()),)
                self.tstart[s, a, k], self.tcount[s, a, k] = len(coef), len(t)
                self.fcount[s, a, k] = sum(len(f) for _, f in t)
                for c, factors in t:
                    coef.append(float(c))
                    nfac.append(len(factors))
                    for var, power in factors:
                        fvar.append(var)
                        fpow.append(power)
        for s in np.flatnonzero(self.terminal):  # a finished robot stays put: probability 1, reward 0
            self.cnt[s, 0], self.s2[s, 0, 0], self.rew[s, 0, 0], self.p[s, 0, 0] = 1, s, 0.0, 1.0
        self.t_coef = np.asarray(coef, dtype=np.float64)
        self.t_nfac = np.asarray(nfac, dtype=np.int64)
        self.t_fstart = np.concatenate([[0], np.cumsum(self.t_nfac)]).astype(np.int64)
        self.f_var = np.asarray(fvar, dtype=np.int64)
        self.f_pow = np.asarray(fpow, dtype=np.int64)


def _pad(lists) -> tuple[np.ndarray, np.ndarray]:
    n = np.array([len(v) for v in lists], dtype=np.int64)
    out = np.zeros((len(lists), max(int(n.max()), 1)), dtype=np.int64)
    for s, v in enumerate(lists):
        out[s, : len(v)] = v
    return n, out


def _passes(model, robots: list[_Robot], local: list[np.ndarray]):
    """Yield ``(h, action (S,), valid (S,), local actions [(S,)] per robot)`` in JointActions' order.

    ``h`` is None (nobody) or the robot given the human; ``valid`` marks the states where this
    choice combination is legal.
    """
    K, C = model.K, model.num_choices
    for h in [None, *range(K)]:
        widths = [(r.human_ch if i == h else r.auto_ch).shape[1] for i, r in enumerate(robots)]
        for combo in itertools.product(*[range(w) for w in widths]):
            valid = np.ones(len(local[0]), dtype=bool)
            action = np.full(len(local[0]), 0 if h is None else (h + 1) * C, dtype=np.int64)
            las = []
            for i, (r, j, si) in enumerate(zip(robots, combo, local)):
                n, ch = (r.human_n, r.human_ch) if i == h else (r.auto_n, r.auto_ch)
                valid &= j < n[si]
                c = ch[si, j]
                action += c * model.strides[i]
                las.append(c + (r.num_auto if i == h else 0))
            yield h, action, valid, las


def _robot_tables(model) -> tuple[list[_Robot], list[np.ndarray], tuple[int, ...]]:
    robots = [_Robot(r) for r in model.robots]
    dims = tuple(r.S for r in robots)
    S = int(np.prod(dims, dtype=np.int64))
    local = [a.astype(np.int64) for a in np.unravel_index(np.arange(S, dtype=np.int64), dims)]
    return robots, local, dims


def estimate_joint_lowering(model, max_bytes: int | None = None) -> JointSize:
    """Rows, outcomes and terms of ``lower_joint(model)``, counted without building them.

    The local tables are built (small); the counts are vectorised over joint states only when
    the joint state space itself is small enough to index (else they are upper bounds from the
    local maxima, which is enough to refuse: the rows alone exceed ``max_bytes``).
    """
    dims = [r.num_states for r in model.robots]
    S = int(np.prod(dims, dtype=object))
    A = model.num_actions
    cap = MAX_BYTES if max_bytes is None else int(max_bytes)
    if S * A * _ROW_B > cap or S > 2**31:
        M = [max([len(row) for row in r.model.rows.values()] + [1]) for r in model.robots]
        out = S * A * int(np.prod(M, dtype=object))
        return JointSize(S, A, S * A, out, 0, 0)
    robots, local, _ = _robot_tables(model)
    live = np.zeros(len(local[0]), dtype=bool)  # a finished joint state has no rows
    for r, si in zip(robots, local):
        live |= ~r.terminal[si]
    pairs = outs = terms = facs = 0
    for h, _, valid, las in _passes(model, robots, local):
        pairs += int(valid.sum())
        valid = valid & live
        n = valid.astype(np.int64)
        for r, si, la in zip(robots, local, las):
            n = n * r.cnt[si, la]
        outs += int(n.sum())
        if h is not None:  # terms: the human robot's local terms, times the others' outcome counts
            hr, hs, hla = robots[h], local[h], las[h]
            others = valid.astype(np.int64)
            for i, (r, si, la) in enumerate(zip(robots, local, las)):
                if i != h:
                    others = others * r.cnt[si, la]
            theta_row = ~hr.const[hs, hla][:, None]
            terms += int((others * np.where(theta_row, hr.tcount[hs, hla], 0).sum(axis=1)).sum())
            facs += int((others * np.where(theta_row, hr.fcount[hs, hla], 0).sum(axis=1)).sum())
    return JointSize(S, A, pairs, outs, terms, facs)


def lower_joint(model, max_bytes: int | None = None) -> LoweredModel:
    """The joint model as a LoweredModel (see the module docstring).

    Args:
        model: a JointSAModel.
        max_bytes: refuse above this many bytes of lowered arrays (default :data:`MAX_BYTES`).

    Returns:
        a LoweredModel with ``state_encoder`` mapping joint tuples to flat indices.

    Raises:
        ModelError: the arrays would exceed ``max_bytes`` (the message names states, actions,
            outcomes and bytes), or a lowered row does not sum to 1.
    """
    cap = MAX_BYTES if max_bytes is None else int(max_bytes)
    size = estimate_joint_lowering(model, cap)
    if size.bytes > cap:
        raise ModelError(
            f"joint model too large to lower: {size.states:,} joint states x {size.actions} actions, "
            f"{size.outcomes:,} outcomes, {size.bytes:,} bytes > cap {cap:,} bytes "
            "(HYBRIDSA_JOINT_LOWER_MAX_BYTES); it runs on the Python engine"
        )
    robots, local, dims = _robot_tables(model)
    K, S, A = model.K, int(np.prod(dims)), model.num_actions
    term = np.ones(S, dtype=bool)
    for r, si in zip(robots, local):
        term &= r.terminal[si]
    # Legal actions in JointActions' order.
    legal = np.zeros((S, A), dtype=np.int64)
    count = np.zeros(S, dtype=np.int64)
    parts = []  # per pass and outcome combination: arrays over the outcomes it adds
    order = 0  # rank of the (action pass, outcome combination): sorts outcomes within a row
    for h, action, valid, las in _passes(model, robots, local):
        idx = np.flatnonzero(valid)
        legal[idx, count[idx]] = action[idx]
        count[idx] += 1
        idx = idx[~term[idx]]  # a finished joint state has no rows
        if not len(idx):
            continue
        sub = [si[idx] for si in local]
        sla = [la[idx] for la in las]
        row_const = np.ones(len(idx), dtype=bool) if h is None else robots[h].const[sub[h], sla[h]]
        for ks in itertools.product(*[range(r.M) for r in robots]):
            ok = np.ones(len(idx), dtype=bool)
            for r, si, la, k in zip(robots, sub, sla, ks):
                ok &= k < r.cnt[si, la]
            if not ok.any():
                order += 1
                continue
            w = np.flatnonzero(ok)
            s2 = np.zeros(len(w), dtype=np.int64)
            rew = np.zeros(len(w))
            prob = np.ones(len(w))
            done = np.ones(len(w), dtype=bool)
            for i, (r, si, la, k) in enumerate(zip(robots, sub, sla, ks)):
                si, la = si[w], la[w]
                nxt = r.s2[si, la, k]
                s2 = s2 * r.S + nxt
                rew += np.where(r.terminal[si], 0.0, r.rew[si, la, k])
                done &= r.terminal[nxt]
                if i != h:
                    prob *= r.p[si, la, k]
            const = row_const[w]
            if h is not None:  # a θ-free human row: its constant probability joins the product
                hp = robots[h].p[sub[h][w], sla[h][w], ks[h]]
                prob = np.where(const, prob * np.nan_to_num(hp), prob)
                ts = robots[h].tstart[sub[h][w], sla[h][w], ks[h]]
                tc = np.where(const, 0, robots[h].tcount[sub[h][w], sla[h][w], ks[h]])
            else:
                ts = tc = np.zeros(len(w), dtype=np.int64)
            parts.append(
                [
                    idx[w] * A + action[idx[w]],
                    np.full(len(w), order),
                    s2,
                    rew,
                    done,
                    prob,
                    const,
                    np.full(len(w), -1 if h is None else h),
                    ts,
                    tc,
                ]
            )
            order += 1
    cat = []
    for j in range(10):  # one field at a time, freeing the pass arrays as we go (peak memory)
        cat.append(np.concatenate([p[j] for p in parts]) if parts else np.zeros(0))
        for p in parts:
            p[j] = None
    del parts
    srt = np.lexsort((cat[1], cat[0]))
    cat[1] = None
    for j in (0, *range(2, 10)):
        cat[j] = cat[j][srt]
    del srt
    row, _, s2, rew, done, prob, const, hrob, ts, tc = cat
    del cat
    row = row.astype(np.int64)
    R, Kout = S * A, len(row)
    row_start = np.zeros(R + 1, dtype=np.int64)
    np.cumsum(np.bincount(row, minlength=R), out=row_start[1:])
    row_const = np.ones(R, dtype=bool)
    row_const[row[~const.astype(bool)]] = False
    const = const.astype(bool)
    # Cumulative probabilities within constant rows, the last forced to 1 (as the Python models do).
    cum = np.full(Kout, np.nan)
    if Kout:
        csum = np.cumsum(np.where(const, prob, 0.0))
        start = row_start[row]
        before = np.where(start > 0, csum[np.maximum(start - 1, 0)], 0.0)
        within = csum - before
        last = np.zeros(Kout, dtype=bool)
        last[row_start[1:][row_start[1:] > row_start[:-1]] - 1] = True
        bad = const & last & (np.abs(within - 1.0) > 1e-9)
        if bad.any():
            k = int(np.flatnonzero(bad)[0])
            raise ModelError(f"joint row {int(row[k])} of the lowered model sums to {within[k]!r}, not 1")
        cum = np.where(const, np.where(last, 1.0, within), np.nan)
    # Monomial terms of the θ rows: the human robot's local terms scaled by the others' constants.
    out_term_start = np.zeros(Kout + 1, dtype=np.int64)
    np.cumsum(tc, out=out_term_start[1:])
    T = int(out_term_start[-1])
    owner = np.repeat(np.arange(Kout), tc)
    local_t = ts[owner] + (np.arange(T) - out_term_start[owner])  # index into the robot's term table
    term_coef = np.zeros(T)
    nfac = np.zeros(T, dtype=np.int64)
    fsrc = np.zeros(T, dtype=np.int64)
    for i, r in enumerate(robots):
        sel = hrob[owner] == i
        if sel.any():
            lt = local_t[sel]
            term_coef[sel] = r.t_coef[lt] * prob[owner[sel]]
            nfac[sel], fsrc[sel] = r.t_nfac[lt], r.t_fstart[lt]
    term_fac_start = np.zeros(T + 1, dtype=np.int64)
    np.cumsum(nfac, out=term_fac_start[1:])
    F = int(term_fac_start[-1])
    fowner = np.repeat(np.arange(T), nfac)
    fidx = fsrc[fowner] + (np.arange(F) - term_fac_start[fowner])
    fac_var = np.zeros(F, dtype=np.int64)
    fac_pow = np.zeros(F, dtype=np.int64)
    for i, r in enumerate(robots):
        sel = hrob[owner[fowner]] == i
        if sel.any():
            fac_var[sel], fac_pow[sel] = r.f_var[fidx[sel]], r.f_pow[fidx[sel]]
    mult = np.array([int(np.prod(dims[i + 1 :], dtype=np.int64)) for i in range(K)], dtype=np.int64)

    def encode_state(s) -> int:
        if len(s) != K:
            raise ValueError(f"a joint state has {K} local states, got {s!r}")
        idx = 0
        for v, d, mu in zip(s, dims, mult):
            v = int(v)
            if not 0 <= v < d:
                raise ValueError(f"joint state {s!r}: local state {v} outside 0..{d - 1}")
            idx += v * int(mu)
        return idx

    def decode_state(i: int) -> tuple:
        if not 0 <= int(i) < S:
            raise ValueError(f"joint state id {i} outside 0..{S - 1}")
        return tuple(int(int(i) // int(mu) % d) for d, mu in zip(dims, mult))

    return LoweredModel(
        "joint",
        "theta",
        S,
        1,
        A,
        S,
        model.dim,
        model.discount,
        legal,
        count,
        term,
        row_start,
        row_const,
        s2,
        np.zeros(Kout, dtype=np.int64),
        s2.copy(),
        rew.astype(np.float64),
        done.astype(bool),
        cum,
        out_term_start,
        term_coef,
        term_fac_start,
        fac_var,
        fac_pow,
        state_encoder=encode_state,
        state_decoder=decode_state,
    )
