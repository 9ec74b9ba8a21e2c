"""Bit rows (hybridsa/models/lowered.py): RockSample lowered per (s, a, rock bit) steps exactly as its rows per
(s, x, a) do, and a compiled search on either layout is the same search, visit for visit.

RockSample(15, 15) lowers only this way (its dense table would have 148 M rows).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from hybridsa.domains.rocksample import RockSample, make_rocksample, make_rocksample_problem
from hybridsa.models.lowered import LoweredModel
from hybridsa.planners.search.compiled import CompiledMCTS
from hybridsa.planners.search.evaluators import RandomRollout
from hybridsa.planners.search.mcts import MCTSSettings
from hybridsa.types import ModelError


def _outcomes(L: LoweredModel, s: int, x: int, a: int) -> list[tuple]:
    """The outcomes of (s, x, a) as (s', x', o, reward, done, p), whichever layout ``L`` has."""
    r = L.row_of(s, x, a)
    lo, hi = L.row_start[r], L.row_start[r + 1]
    out, prev = [], 0.0
    for k in range(lo, hi):
        x2 = int((x & L.out_x_and[k]) | L.out_x2[k]) if L.bit_rows else int(L.out_x2[k])
        out.append(
            (
                int(L.out_s2[k]),
                x2,
                int(L.out_o[k]),
                float(L.out_reward[k]),
                bool(L.out_done[k]),
                float(L.out_cum[k] - prev),
            )
        )
        prev = L.out_cum[k]
    return out


@pytest.mark.parametrize("n,k", [(5, 3), (7, 8)])
def test_bit_rows_step_as_the_dense_rows(n, k):
    m, _ = make_rocksample(n, k, seed=1)
    dense, bits = m.lower_dense(), m.lower_bit_rows()
    assert bits.bit_rows and not dense.bit_rows
    assert len(bits.row_start) - 1 <= 2 * m.num_states * m.num_actions
    for s in range(m.num_states):
        for x in range(m.num_hidden):
            for a in range(m.num_actions):
                assert _outcomes(bits, s, x, a) == _outcomes(dense, s, x, a), (s, x, a)


def test_rocksample_15_15_lowers_to_bit_rows():
    L = make_rocksample_problem(15, 15).model.lower()
    assert L.bit_rows and L.num_hidden == 2**15
    assert len(L.row_start) - 1 < 2 * L.num_states * L.num_actions  # against 148 M rows per (s, x, a)


class _BitRowsRockSample(RockSample):
    """RockSample(7, 8) that lowers to bit rows although its dense rows fit (to compare the two in one search)."""

    def lower(self):
        return self.lower_bit_rows()


def _search(model, seed: int = 3, n_sims: int = 3000):
    problem = make_rocksample_problem(7, 8)
    st = MCTSSettings(max_depth=30, exploration=20.0, seed=seed)
    planner = CompiledMCTS(model, st, evaluator=RandomRollout(batched=False))
    res = planner.plan(problem.initial_state, problem.prior, n_sims)
    t = planner.tree
    return res.action, t.edge_n[0].copy(), t.edge_q[0].copy()


def test_a_search_on_bit_rows_is_the_same_search():
    base, _ = make_rocksample(7, 8)
    bits = _BitRowsRockSample(7, base.rocks)
    assert bits.lower().bit_rows
    a1, n1, q1 = _search(base)
    a2, n2, q2 = _search(bits)
    assert a1 == a2 and np.array_equal(n1, n2) and np.allclose(q1, q2, rtol=0, atol=1e-12)


def test_a_wrong_bit_mask_changes_the_search():
    """The control: bit rows whose sample does not clear the rock's bit are another model, and the test sees it."""
    base, _ = make_rocksample(7, 8)

    class NoClear(RockSample):
        def lower(self):
            L = self.lower_bit_rows()
            return dataclasses.replace(L, out_x_and=np.full_like(L.out_x_and, L.num_hidden - 1))

    wrong = NoClear(7, base.rocks)
    _, n1, q1 = _search(base)
    _, n2, q2 = _search(wrong)
    assert not (np.array_equal(n1, n2) and np.allclose(q1, q2))


def test_ill_formed_bit_rows_are_refused():
    L = make_rocksample(5, 3, seed=1)[0].lower_bit_rows()
    with pytest.raises(ModelError, match="bit rows"):
        dataclasses.replace(L, row_bit=np.full_like(L.row_bit, 7))  # no bit 7 in a 3-rock mask
    with pytest.raises(ModelError, match="bit rows"):
        dataclasses.replace(L, out_x_and=L.out_x_and[:-1])
