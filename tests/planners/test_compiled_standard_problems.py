"""RockSample and Tag on the compiled back end (issue #18): lowering and statistical equivalence.

``RockSample.lower_dense`` is a vectorised build; it must give the very arrays of the generic
``OutcomeModel.lower`` (one Python ``outcomes`` call per row).  The searches are compared as in
``test_compiled_equivalence.py``: 100 Python and 300 compiled seeded searches, root Q and visit
fractions by Welch z, chosen actions by chi-square.
"""

from __future__ import annotations

import numpy as np
import pytest

from hybridsa.domains.rocksample import RockSample, make_rocksample, make_rocksample_problem
from hybridsa.domains.tag import make_tag_problem
from hybridsa.models.outcome_model import OutcomeModel
from hybridsa.planners.search.compiled import can_compile
from hybridsa.planners.search.evaluators import RandomRollout
from tests.planners.test_compiled_equivalence import assert_equivalent

FIELDS = (
    "legal",
    "legal_count",
    "terminal",
    "row_start",
    "row_const",
    "out_s2",
    "out_x2",
    "out_o",
    "out_reward",
    "out_done",
    "out_cum",
    "out_term_start",
    "term_coef",
    "term_fac_start",
    "fac_var",
    "fac_pow",
)


@pytest.mark.parametrize("n,k", [(5, 3), (6, 4)])
def test_rocksample_vectorised_lowering_equals_generic(n, k):
    m, _ = make_rocksample(n, k, seed=1)
    fast, ref = m.lower_dense(), OutcomeModel.lower(m)
    for f in FIELDS:
        assert np.array_equal(getattr(fast, f), getattr(ref, f)), f


def test_rocksample_lowering_detects_a_changed_model():
    m, _ = make_rocksample(5, 3, seed=1)
    other = RockSample(5, m.rocks, half_efficiency=10.0)  # a different sensor
    assert not np.array_equal(m.lower_dense().out_cum, OutcomeModel.lower(other).out_cum)


def test_standard_problems_compile():
    for p in (make_tag_problem(), make_rocksample_problem(5, 3)):
        assert can_compile(p.model, RandomRollout(batched=False))


def test_tag_search_equivalent():
    p = make_tag_problem(robot_start=12)
    assert_equivalent(
        p.model,
        p.initial_state,
        p.prior,
        100,
        {"max_depth": 8, "exploration": 10.0},
        evaluator=lambda: RandomRollout(batched=False),
    )


def test_rocksample_search_equivalent():
    p = make_rocksample_problem(5, 3, seed=1)
    assert_equivalent(
        p.model,
        p.initial_state,
        p.prior,
        100,
        {"max_depth": 10, "exploration": 10.0},
        evaluator=lambda: RandomRollout(batched=False),
    )


def test_compiled_planner_contract_on_rocksample_7_8_and_tag():
    from hybridsa.planners.search.compiled import CompiledMCTS
    from hybridsa.planners.search.mcts import MCTSSettings
    from tests.contracts import check_planner

    for p in (make_rocksample_problem(7, 8), make_tag_problem()):
        planner = CompiledMCTS(
            p.model, MCTSSettings(seed=0, max_depth=20, exploration=10.0), evaluator=RandomRollout(batched=False)
        )
        res = check_planner(planner, p.initial_state, p.prior, p.model, simulations=300)
        assert res.info["engine"] == "compiled"
