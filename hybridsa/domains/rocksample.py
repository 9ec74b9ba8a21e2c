"""RockSample(n, k) (Smith & Simmons 2004) as a generative MOMDP: the robot's cell is observed.

Source: T. Smith and R. Simmons, "Heuristic Search Value Iteration for POMDPs", UAI 2004, §5
(RockSample).  An n x n grid holds k rocks at known cells, each good or bad (unknown, 1/2 each).

* **State.** Observable ``s``: the robot's cell ``y * n + x`` (column x grows east, row y grows
  north), plus the exit state ``n * n`` (terminal).  Hidden ``x``: a k-bit mask, bit i set when
  rock i is good.
* **Actions** (the order of Silver & Veness's POMCP code, rocksample.cpp): 0 north, 1 east,
  2 south, 3 west, 4 sample, 5 + i check rock i.
* **Dynamics.** Moves are deterministic.  Moving east from the east column exits (+10, the episode
  ends).  Sampling the rock under the robot gives +10 if it is good and -10 if bad, and the rock
  becomes bad.  Checking rock i returns "good" or "bad" correctly with probability
  ``(1 + eta) / 2``, ``eta = 2 ** (-d / d0)``, d the Euclidean distance to the rock and d0 the
  half-efficiency distance (20 in HSVI's instances).  Moves and samples observe "none".  Every
  other step rewards 0; discount 0.95.
* **Legal actions.** As in POMCP's ``GenerateLegal``: no move off the north, south or west edge,
  and ``sample`` only on a rock's cell (HSVI's file gives these no-op transitions instead; a
  planner gains nothing from them).
* **Observations** ``o = s' * 3 + signal`` with signal 0 none, 1 good, 2 bad (``o`` determines
  ``s'``, as the search tree needs).

Instances: rock cells and start for (7, 8) and (11, 11) are those of the standard files
(``RockSample_7_8.pomdpx``, ``RockSample_11_11.pomdp``) as listed in Silver & Veness's POMCP
source (``ROCKSAMPLE::Init_7_8``, ``Init_11_11``): start (0, 3) and (0, 5).  (15, 15) has no fixed layout
there (``InitGeneral`` draws the rocks from the C library's ``rand`` seeded 0, so its cells depend on the platform);
its cells and start (0, 9) are DESPOT.jl's ``init_15_15`` (the Julia port of DESPOT's RockSample, whose (7, 8) and
(11, 11) layouts are the standard ones), read from its (row, column) with row 0 at the north edge.  Other (n, k) use
seeded random distinct rock cells (documented in :func:`rock_positions`) and start (0, n // 2).

The flat POMDP of the classic files (robot cell x rocks + one exit state: 12,545 states for
(7, 8)) is :meth:`RockSample.to_sparse_pomdp` with the signal as the only observation.
"""

from __future__ import annotations

import math

import numpy as np

from hybridsa.beliefs.categorical import CategoricalBelief
from hybridsa.beliefs.state_particles import flip_bits
from hybridsa.models.outcome_model import OutcomeModel
from hybridsa.types import ModelError, Problem, check_index, check_indices

NORTH, EAST, SOUTH, WEST, SAMPLE = 0, 1, 2, 3, 4
NONE, GOOD, BAD = 0, 1, 2
MOVES = ((0, 1), (1, 0), (0, -1), (-1, 0))  # (dx, dy) of N, E, S, W

#: the most rows (s, x, a) :meth:`RockSample.lower_dense` builds (each costs ~100 bytes; (11, 11) has 4.0M)
MAX_LOWERED_ROWS = 20_000_000

STANDARD = {
    (7, 8): ([(2, 0), (0, 1), (3, 1), (6, 3), (2, 4), (3, 4), (5, 5), (1, 6)], (0, 3)),
    (11, 11): ([(0, 3), (0, 7), (1, 8), (2, 4), (3, 3), (3, 8), (4, 3), (5, 8), (6, 1), (9, 3), (9, 9)], (0, 5)),
    # DESPOT.jl's init_15_15 (the module docstring), (x, y) = (column, 14 - row), in its rock order
    (15, 15): (
        [(0, 7), (0, 11), (1, 12), (2, 8), (3, 7), (3, 12), (4, 7), (5, 12)]
        + [(6, 5), (9, 7), (9, 13), (11, 6), (13, 4), (14, 5), (12, 12)],
        (0, 9),
    ),
}


def rock_positions(n: int, k: int, seed: int = 0) -> tuple[list[tuple[int, int]], tuple[int, int]]:
    """Rock cells ``[(x, y)] * k`` and the start cell of RockSample(n, k).

    The standard instances (7, 8), (11, 11) and (15, 15) return the published layouts; any other (n, k)
    draws k distinct cells with ``np.random.default_rng(seed)`` and starts at (0, n // 2).
    """
    if (n, k) in STANDARD:
        rocks, start = STANDARD[(n, k)]
        return list(rocks), start
    if not 1 <= k <= n * n:
        raise ValueError(f"RockSample needs 1 <= k <= n*n, got n={n}, k={k}")
    cells = np.random.default_rng(seed).choice(n * n, size=k, replace=False)
    return [(int(c % n), int(c // n)) for c in cells], (0, n // 2)


class RockSample(OutcomeModel):
    """RockSample(n, k) as a generative MOMDP (see the module docstring).

    Args:
        n: grid size.
        rocks: list of k rock cells (x, y).
        half_efficiency: d0 of the sensor (20 in HSVI's instances).
        discount: gamma (0.95).
        good_reward / bad_penalty / exit_reward: +10, -10, +10 in the literature.
    """

    num_signals = 3

    def __init__(
        self,
        n: int,
        rocks,
        half_efficiency: float = 20.0,
        discount: float = 0.95,
        good_reward: float = 10.0,
        bad_penalty: float = -10.0,
        exit_reward: float = 10.0,
    ):
        rocks = [tuple(int(v) for v in r) for r in rocks]
        if len(set(rocks)) != len(rocks) or any(not (0 <= x < n and 0 <= y < n) for x, y in rocks):
            raise ValueError(f"rocks must be distinct cells of the {n}x{n} grid, got {rocks}")
        if half_efficiency <= 0:
            raise ValueError(f"half_efficiency must be > 0, got {half_efficiency}")
        self.n, self.rocks, self.k = n, rocks, len(rocks)
        self.exit = n * n
        self.num_states, self.num_hidden, self.num_actions = n * n + 1, 2**self.k, 5 + self.k
        self.discount = float(discount)
        self.good_reward, self.bad_penalty, self.exit_reward = good_reward, bad_penalty, exit_reward
        self.rock_at = {y * n + x: i for i, (x, y) in enumerate(rocks)}
        # accuracy[s][i]: P(correct reading) of checking rock i from cell s
        self.accuracy = [
            [0.5 * (1.0 + 2.0 ** (-math.hypot(s % n - rx, s // n - ry) / half_efficiency)) for rx, ry in rocks]
            for s in range(n * n)
        ]
        self.terminal = np.zeros(self.num_states, dtype=bool)
        self.terminal[self.exit] = True
        self._actions = [self._legal(s) for s in range(self.num_states)]
        self.names = {"actions": ["north", "east", "south", "west", "sample"] + [f"check{i}" for i in range(self.k)]}
        self._init_cache()
        self._tables()
        self._evidence: dict = {}  # history -> (free rocks, llr): the particle belief's proposals (_rock_evidence)

    def _legal(self, s: int) -> tuple[int, ...]:
        if s == self.exit:
            return (NORTH,)  # never acted in (the episode has ended)
        x, y = s % self.n, s // self.n
        acts = [EAST]
        if y + 1 < self.n:
            acts.append(NORTH)
        if y > 0:
            acts.append(SOUTH)
        if x > 0:
            acts.append(WEST)
        if s in self.rock_at:
            acts.append(SAMPLE)
        acts.extend(range(5, 5 + self.k))
        return tuple(sorted(acts))

    def actions(self, s: int) -> tuple[int, ...]:
        """Legal actions in cell ``s`` (see the module docstring)."""
        return self._actions[s]

    def outcomes(self, s: int, x: int, a: int) -> list[tuple[float, tuple]]:
        """Exact one-step distribution ``[(p, (s', x', r, done, o))]``."""
        n = self.n
        if s == self.exit:
            return [(1.0, (s, x, 0.0, True, s * 3 + NONE))]
        cx, cy = s % n, s // n
        if a < SAMPLE:
            dx, dy = MOVES[a]
            nx, ny = cx + dx, cy + dy
            if nx >= n:
                return [(1.0, (self.exit, x, self.exit_reward, True, self.exit * 3 + NONE))]
            if not (0 <= nx and 0 <= ny < n):
                return [(1.0, (s, x, 0.0, False, s * 3 + NONE))]  # illegal here; a no-op if forced
            s2 = ny * n + nx
            return [(1.0, (s2, x, 0.0, False, s2 * 3 + NONE))]
        if a == SAMPLE:
            i = self.rock_at.get(s)
            if i is None:
                return [(1.0, (s, x, 0.0, False, s * 3 + NONE))]  # illegal here; a no-op if forced
            good = (x >> i) & 1
            r = self.good_reward if good else self.bad_penalty
            return [(1.0, (s, x & ~(1 << i), r, False, s * 3 + NONE))]
        i = a - 5
        acc = self.accuracy[s][i]
        right, wrong = (GOOD, BAD) if (x >> i) & 1 else (BAD, GOOD)
        if acc >= 1.0:  # checking from the rock's own cell is exact (eta = 1)
            return [(1.0, (s, x, 0.0, False, s * 3 + right))]
        return [(acc, (s, x, 0.0, False, s * 3 + right)), (1.0 - acc, (s, x, 0.0, False, s * 3 + wrong))]

    def is_terminal(self, s: int) -> bool:
        return s == self.exit

    # ----- fast path (the search calls step millions of times) -----
    # No step_batch on purpose: the engine's batched rollouts cache batches per (s, x, depth)
    # key, and 50 x 256 x depth keys rarely recur, so sequential rollouts are ~14x faster here
    # (5,168 vs 363 sims/s, measured on the loaded 2-core test machine).
    def _tables(self) -> None:
        """Per (s, move) the deterministic ``(s', r, done, o)`` (taken from :meth:`outcomes`)."""
        self._move = []
        for s in range(self.num_states):
            row = []
            for a in range(4):
                _, (s2, _x, r, done, o) = self.outcomes(s, 0, a)[0]
                row.append((s2, r, done, o))
            self._move.append(row)

    def step(self, s: int, x: int, a: int, rng):
        """Sample ``(s', x', r, done, o)``; draws as :meth:`outcomes` orders them (same stream use).

        Raises:
            IndexRangeError: an action outside ``0 .. num_actions - 1`` (a negative one would wrap into a move).
        """
        if not 0 <= a < self.num_actions:
            check_index(a, self.num_actions, "action a", "RockSample.step")
        if a >= 5:
            i = a - 5
            if s == self.exit:
                return (s, x, 0.0, True, s * 3)
            # outcomes lists (right, wrong); the generic sampler picks "right" iff u < accuracy
            right = rng.random() < self.accuracy[s][i] if self.accuracy[s][i] < 1.0 else True
            return (s, x, 0.0, False, s * 3 + (GOOD if ((x >> i) & 1) == right else BAD))
        if a < SAMPLE:
            s2, r, done, o = self._move[s][a]
            return (s2, x, r, done, o)
        return OutcomeModel.step(self, s, x, a, rng)

    # ----- particle belief hooks (hybridsa/beliefs/state_particles.py) -----
    def propagate_hidden(self, s: int, a: int, s2: int, o, xs: np.ndarray, u: np.ndarray):
        """The real step ``(s, a, s2, o)`` applied to particles ``xs`` (k,) at once.

        The rock mask moves deterministically (a sample clears its rock's bit), so ``u`` is unused.

        Returns:
            ``(x2 (k,) int64, w (k,))``: the masks after the step and ``w = P(s2, o | s, x, a)``: 0 or 1 for moves
            and samples (whether ``s2`` and ``o`` are the ones the step gives), ``acc`` or ``1 - acc`` for a check
            as the reading agrees with the particle's rock or not (``o = None``: the signal is not conditioned on).
        """
        check_indices(
            "RockSample.propagate_hidden",
            (s, self.num_states, "state s"),
            (a, self.num_actions, "action a"),
            (s2, self.num_states, "next state s2"),
        )
        xs = np.asarray(xs, dtype=np.int64)
        if s == self.exit:  # never updated in an episode (it has ended); the step is a no-op
            return xs, np.full(len(xs), float(s2 == s and o in (None, s * 3)))
        if a <= SAMPLE:
            if a < SAMPLE:
                t2, _r, _d, want = self._move[s][a]
            else:
                t2, want = s, s * 3 + NONE
            ok = float(s2 == t2 and o in (None, want))
            i = self.rock_at.get(s) if a == SAMPLE else None
            x2 = xs if i is None else xs & ~(1 << i)
            return x2, np.full(len(xs), ok)
        i = a - 5
        if s2 != s or (o is not None and (o // 3 != s or o % 3 == NONE)):
            return xs, np.zeros(len(xs))
        if o is None:
            return xs, np.ones(len(xs))
        acc = self.accuracy[s][i]
        agree = ((xs >> i) & 1).astype(bool) == (o % 3 == GOOD)
        return xs, np.where(agree, acc, 1.0 - acc)

    def _rock_evidence(self, history) -> tuple[np.ndarray, np.ndarray]:
        """``(free (F,), llr (k,))`` after the real steps ``history`` (tuples ``(s, a, s2, o)``): the rocks not yet
        collected, and per rock the summed log likelihood ratio (good : bad) of its checks (±inf after an exact
        reading; nan after two exact readings that contradict each other).

        Memoised by history (a belief asks up to three times an update, and the next update's history extends this
        one's by a step), so an episode costs one pass over each step instead of one per update.
        """
        hit = self._evidence.get(history)
        if hit is not None:
            return hit
        prev = self._evidence.get(history[:-1]) if history else None
        if prev is not None:
            collected, llr, todo = set(range(self.k)) - set(prev[0].tolist()), prev[1].tolist(), history[-1:]
        else:
            collected, llr, todo = set(), [0.0] * self.k, history
        for s, a, _s2, o in todo:  # Python floats: inf - inf is nan here without a numpy warning
            if a == SAMPLE and s in self.rock_at:
                collected.add(self.rock_at[s])
            elif a >= 5 and s != self.exit and o is not None and o % 3 != NONE:
                acc = self.accuracy[s][a - 5]
                sign = 1.0 if o % 3 == GOOD else -1.0
                llr[a - 5] += sign * (math.inf if acc >= 1.0 else math.log(acc / (1.0 - acc)))
        out = (np.array([i for i in range(self.k) if i not in collected], dtype=np.int64), np.array(llr))
        if len(self._evidence) >= 256:  # bounded: a long run of many beliefs must not grow it without end
            self._evidence.clear()
        self._evidence[history] = out
        return out

    def _flip(self, history, x: np.ndarray, rng: np.random.Generator, invariant: bool) -> np.ndarray:
        """Each mask of ``x`` (k,) with one random uncollected rock flipped; with ``invariant`` the flip is a
        Metropolis-Hastings move on the posterior after ``history`` (see :meth:`propose_hidden`)."""
        free, llr = self._rock_evidence(history)
        if len(free) == 0:
            return x
        return flip_bits(x, free, llr, invariant, rng)

    def propose_hidden(self, history, particles: np.ndarray, k: int, rng: np.random.Generator, invariant: bool):
        """``k`` reinvigoration candidates: rock masks after the real steps ``history``, which ``particles`` (n,)
        have been conditioned on (the state belief then moves them through the latest step and keeps those
        consistent with its observation).

        POMCP's local move on RockSample: a random particle with one random rock flipped, among the rocks not
        collected (a collected rock is known bad).  With ``invariant`` the flip is a Metropolis-Hastings move on the
        posterior after ``history``: the rocks are independent and good with probability 1/2 a priori, so its odds
        for rock i are ``exp(llr_i)``, ``llr_i`` the summed log likelihood ratio of the checks of rock i, and the
        flip is accepted with probability ``min(1, exp(±llr_i))`` (rejected: the particle unchanged).  The move
        leaves that posterior invariant, so reinvigorating with it does not bias the belief; without ``invariant``
        (a deprivation refill) every flip is kept.
        """
        x = np.asarray(particles, dtype=np.int64)[rng.integers(len(particles), size=k)]
        return self._flip(history, x, rng, invariant)

    def move_hidden(self, history, particles: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """One Metropolis-Hastings flip (:meth:`propose_hidden`) of every particle (n,), shape (n,), run by the state
        belief after each update: the rocks never change, so resampling alone only ever loses distinct masks."""
        return self._flip(history, np.asarray(particles, dtype=np.int64), rng, True)

    def hidden_summary(self) -> np.ndarray:
        """A linear summary of a belief over the rock mask for a net's features (``features.categorical=summary``):
        column i is bit i, so ``probs @ M`` is each rock's probability of being good and not yet sampled. Shape
        (2**k, k) float64."""
        x = np.arange(self.num_hidden)
        return ((x[:, None] >> np.arange(self.k)[None, :]) & 1).astype(np.float64)

    def lower(self):
        """This model as arrays for the compiled search: *bit rows* (:meth:`lower_bit_rows`), one or two per
        ``(s, a)``.  The same outcomes as the rows per ``(s, x, a)`` of :meth:`lower_dense`, the same search visit
        for visit (tests/planners/test_bit_rows.py), and faster: the loop ran 1.4x (7, 8) and 3.3x (11, 11) the
        simulations per second of the dense rows, whose table outgrows the cache (4.0 M rows on (11, 11)), in one
        process (benchmarks/results/bit_rows_throughput.txt); (15, 15)'s 148 M dense rows become 7,910."""
        return self.lower_bit_rows()

    def lower_bit_rows(self):
        """This model as *bit rows* (hybridsa/models/lowered.py): a move has one row per ``(s, a)``, a sample or a
        check two, one per value of the rock's bit, with the outcomes of :meth:`lower_dense` in its order (a check's
        right reading first); a sample clears the rock's bit (``x' = x & ~(1 << i)``)."""

        S, X, A = self.num_states, self.num_hidden, self.num_actions
        cells = self.n * self.n
        legal = np.zeros((S, A), dtype=bool)
        for s in range(cells):
            legal[s, list(self._actions[s])] = True
        rock = np.full(S, -1, dtype=np.int64)
        for c, i in self.rock_at.items():
            rock[c] = i
        sa = np.arange(S * A)
        sg, ag = sa // A, sa % A
        live = legal[sg, ag]
        sample, check = ag == SAMPLE, ag >= 5
        bit = np.where(live & sample, rock[sg], np.where(live & check, ag - 5, -1))
        # rows: per (s, a) one, or two (bit 0, bit 1); an illegal (s, a) gets one empty row
        nrows = np.where(bit >= 0, 2, 1)
        row_base = np.zeros(S * A, dtype=np.int64)
        np.cumsum(nrows[:-1], out=row_base[1:])
        R = int(nrows.sum())
        # each row's (s, a, bit value)
        rs = np.repeat(sg, nrows)
        ra = np.repeat(ag, nrows)
        rlive = np.repeat(live, nrows)
        rbit = np.repeat(bit, nrows)
        rval = np.arange(R) - np.repeat(row_base, nrows)  # 0 or 1: the bit's value of this row
        acc = np.ones(R)
        chk = rlive & (ra >= 5)
        acc[chk] = np.asarray(self.accuracy)[rs[chk], ra[chk] - 5]
        two = chk & (acc < 1.0)
        count = rlive.astype(np.int64) + two
        row_start = np.zeros(R + 1, dtype=np.int64)
        np.cumsum(count, out=row_start[1:])
        K = int(row_start[-1])
        first = row_start[:-1][rlive]
        s_, a_, b_, v_, two_, acc_ = rs[rlive], ra[rlive], rbit[rlive], rval[rlive], two[rlive], acc[rlive]
        mv, smp, ck = a_ < SAMPLE, a_ == SAMPLE, a_ >= 5
        s2 = s_.copy()
        r1 = np.zeros(len(s_))
        d1 = np.zeros(len(s_), dtype=bool)
        for j in np.flatnonzero(mv):
            s2[j], r1[j], d1[j], _o = self._move[s_[j]][a_[j]]
        good = v_ == 1
        r1 = np.where(smp, np.where(good, self.good_reward, self.bad_penalty), r1)
        right = np.where(good, GOOD, BAD)
        out_s2 = np.empty(K, dtype=np.int64)
        out_or = np.zeros(K, dtype=np.int64)
        out_and = np.full(K, X - 1, dtype=np.int64)
        out_o = np.empty(K, dtype=np.int64)
        out_r = np.zeros(K)
        out_d = np.zeros(K, dtype=bool)
        prob = np.empty(K)
        cum = np.ones(K)
        out_s2[first], out_o[first] = s2, s2 * 3 + np.where(ck, right, NONE)
        out_and[first] = np.where(smp, (X - 1) & ~(1 << np.maximum(b_, 0)), X - 1)
        out_r[first], out_d[first], prob[first] = r1, d1, np.where(two_, acc_, 1.0)
        cum[first] = np.where(two_, acc_, 1.0)
        second = first[two_] + 1
        out_s2[second] = s2[two_]
        out_o[second] = s_[two_] * 3 + np.where(good[two_], BAD, GOOD)
        prob[second] = 1.0 - acc_[two_]
        return self._lowered(
            row_start,
            R,
            out_s2,
            out_or,
            out_o,
            out_r,
            out_d,
            cum,
            prob,
            row_base=row_base,
            row_bit=bit,
            out_x_and=out_and,
        )

    def lower_dense(self):
        """This model as rows per ``(s, x, a)``, built with numpy (no per-row Python).

        The same rows, outcomes and order as :meth:`OutcomeModel.lower` (tested equal): a move
        or a sample has one outcome, a check two (right reading first, as :meth:`outcomes`
        lists them) unless it is exact.  RockSample(11, 11) has 4.0M rows and 6.6M outcomes;
        ``benchmarks/speed/standard_problems_memory.py`` reports the bytes.
        """

        n = self.n
        S, X, A = self.num_states, self.num_hidden, self.num_actions
        if S * X * A > MAX_LOWERED_ROWS:  # (15, 15): 148M rows, tens of GB
            raise ModelError(
                f"RockSample({n}, {self.k}) has {S * X * A:,} rows (s, x, a), over the {MAX_LOWERED_ROWS:,} that "
                "lower densely: use lower_bit_rows()"
            )
        cells = n * n
        legal = np.zeros((S, A), dtype=bool)
        for s in range(cells):
            legal[s, list(self._actions[s])] = True
        # per (s, a): the first outcome's s', reward and done for moves (from the fast-path table)
        s2_sa = np.repeat(np.arange(S)[:, None], A, axis=1)
        r_sa = np.zeros((S, A))
        d_sa = np.zeros((S, A), dtype=bool)
        for s in range(cells):
            for a in range(4):
                s2_sa[s, a], r_sa[s, a], d_sa[s, a], _o = self._move[s][a]
        acc = np.ones((S, A))
        acc[:cells, 5:] = np.array(self.accuracy)
        rock = np.full(S, -1, dtype=np.int64)
        for c, i in self.rock_at.items():
            rock[c] = i
        sg, xg, ag = (g.ravel() for g in np.meshgrid(np.arange(S), np.arange(X), np.arange(A), indexing="ij"))
        live = legal[sg, ag]
        two = live & (ag >= 5) & (acc[sg, ag] < 1.0)
        count = live.astype(np.int64) + two
        row_start = np.zeros(len(count) + 1, dtype=np.int64)
        np.cumsum(count, out=row_start[1:])
        K = int(row_start[-1])
        sg, xg, ag, two = sg[live], xg[live], ag[live], two[live]
        first = row_start[:-1][live]
        move, sample, check = ag < SAMPLE, ag == SAMPLE, ag >= 5
        s2 = np.where(move, s2_sa[sg, ag], sg)
        ri = np.where(sample, rock[sg], np.where(check, ag - 5, 0))
        good = ((xg >> np.maximum(ri, 0)) & 1).astype(bool)
        x2 = np.where(sample, xg & ~(1 << np.maximum(ri, 0)), xg)
        right = np.where(good, GOOD, BAD)
        o1 = s2 * 3 + np.where(check, right, NONE)
        r1 = np.where(move, r_sa[sg, ag], np.where(sample, np.where(good, self.good_reward, self.bad_penalty), 0.0))
        p1 = np.where(two, acc[sg, ag], 1.0)

        out_s2 = np.empty(K, dtype=np.int64)
        out_x2 = np.empty(K, dtype=np.int64)
        out_o = np.empty(K, dtype=np.int64)
        out_r = np.zeros(K)
        out_d = np.zeros(K, dtype=bool)
        prob = np.empty(K)
        cum = np.ones(K)
        out_s2[first], out_x2[first], out_o[first] = s2, x2, o1
        out_r[first], out_d[first], prob[first] = r1, np.where(move, d_sa[sg, ag], False), p1
        cum[first] = np.where(two, p1, 1.0)
        second = first[two] + 1
        out_s2[second], out_x2[second] = s2[two], x2[two]
        out_o[second] = sg[two] * 3 + np.where(good[two], BAD, GOOD)
        prob[second] = 1.0 - p1[two]
        return self._lowered(row_start, S * X * A, out_s2, out_x2, out_o, out_r, out_d, cum, prob)

    def _lowered(self, row_start, R, out_s2, out_x2, out_o, out_r, out_d, cum, prob, **bit_rows):
        """The LoweredModel of these outcome arrays (constant rows, no θ), legal actions padded as
        ``build_lowered`` lays them out; ``bit_rows``: row_base, row_bit, out_x_and."""
        from hybridsa.models.lowered import LoweredModel

        S, X, A, K = self.num_states, self.num_hidden, self.num_actions, len(out_s2)
        lg = np.zeros((S, A), dtype=np.int64)
        cnt = np.array([len(acts) for acts in self._actions], dtype=np.int64)
        for s, acts in enumerate(self._actions):
            lg[s, : len(acts)] = acts
        return LoweredModel(
            "tabular",
            "categorical",
            S,
            X,
            A,
            self.num_observations,
            0,
            self.discount,
            lg,
            cnt,
            self.terminal.copy(),
            row_start,
            np.ones(R, dtype=bool),
            out_s2,
            out_x2,
            out_o,
            out_r,
            out_d,
            cum,
            np.arange(K + 1, dtype=np.int64),
            prob,
            np.zeros(K + 1, dtype=np.int64),
            np.zeros(0, dtype=np.int64),
            np.zeros(0, dtype=np.int64),
            **bit_rows,
        )

    def start_cell(self, start: tuple[int, int]) -> int:
        """The state index of grid cell ``start = (x, y)``."""
        return start[1] * self.n + start[0]

    def to_classic_pomdp(self):
        """The flat POMDP of the classic ``.pomdp`` files: ``n*n*2^k + 1`` states, signals only.

        Returns:
            ``(SparsePOMDP, index)`` with ``index[(cell, rocks)] -> flat state``.
        """
        return self.to_sparse_pomdp(observe=lambda o: o % 3, states=range(self.n * self.n))


def make_rocksample(
    n: int = 7, k: int = 8, seed: int = 0, half_efficiency: float = 20.0, discount: float = 0.95
) -> tuple[RockSample, int]:
    """RockSample(n, k) and its start cell (see :func:`rock_positions`)."""
    rocks, start = rock_positions(n, k, seed)
    m = RockSample(n, rocks, half_efficiency, discount)
    return m, m.start_cell(start)


def make_rocksample_problem(
    n: int = 7, k: int = 8, seed: int = 0, half_efficiency: float = 20.0, discount: float = 0.95, max_steps: int = 100
) -> Problem:
    """RockSample(n, k) as an episode: rocks good independently with probability 1/2.

    The episode ends at the exit or after ``max_steps`` (no failure: the literature scores the
    discounted return).
    """
    model, s0 = make_rocksample(n, k, seed, half_efficiency, discount)
    prior = CategoricalBelief.uniform(model.num_hidden, model)
    return Problem(
        name=f"rocksample_{n}_{k}",
        model=model,
        prior=prior,
        initial_state=s0,
        sample_hidden=lambda rng: int(rng.integers(model.num_hidden)),
        max_steps=max_steps,
        timeout_is_failure=False,
        info={
            "rocks": model.rocks,
            "n": n,
            "k": k,
            "seed": seed,
            "half_efficiency": float(half_efficiency),
            "discount": float(discount),
        },
    )
