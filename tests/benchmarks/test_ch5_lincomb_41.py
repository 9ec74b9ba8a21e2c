"""benchmarks/chapters/ch5_lincomb_41.py: its exact collapse table and true-world costs, checked by hand."""

from __future__ import annotations

import pytest

from hybridsa.domains.sa_mixture import lincomb_sosas, make_lincomb_problem
from tests.eval_modules import load_benchmark

lc = load_benchmark("ch5_lincomb_41")


def test_collapse_table_one_attempt_by_hand():
    (row,) = lc.collapse_table(ns=(1,))
    # SO-SAS: success (0.6) -> B(MC1) = 0.9, failure (0.4) -> 0.1
    assert row["sosas_E_B_MC1"] == pytest.approx(0.6 * 0.9 + 0.4 * 0.1)
    # simplex: after a success E[θ1] = (0.05 + 0.8/3) / 0.5, after a failure (0.45 - 0.8/3) / 0.5
    assert row["simplex_E_mean_theta1"] == pytest.approx(0.6 * (0.05 + 0.8 / 3) / 0.5 + 0.4 * (0.45 - 0.8 / 3) / 0.5)
    assert row["sosas_P_collapsed"] == 0.0


def test_collapse_grows_for_sosas_while_the_simplex_error_shrinks():
    rows = lc.collapse_table(ns=(5, 50))
    assert rows[1]["sosas_P_collapsed"] > rows[0]["sosas_P_collapsed"]
    assert rows[1]["simplex_E_abs_error"] < rows[0]["simplex_E_abs_error"]


def test_true_cost_of_always_robot_is_tasks_times_robot_cost():
    prob = make_lincomb_problem(num_tasks=6, robot_cost=2.0)
    # with a uniform prior the simplex model never tries the human at robot cost 2: 6 tasks x 2
    assert lc.true_cost(prob.model, prob.prior, 0, prob.max_steps, prob.model) == pytest.approx(12.0)
    # the SO-SAS explores (MC1 would save 0.67 a task), collapses and keeps a human who fails 40 %
    sosas = lincomb_sosas(num_tasks=6, robot_cost=2.0)
    assert lc.true_cost(sosas, sosas.prior_belief(), 0, prob.max_steps, prob.model) > 13.0
