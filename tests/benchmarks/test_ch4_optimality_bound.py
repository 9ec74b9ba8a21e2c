"""The Ch.4 exact bound: V* >= both MDP baselines, with equality for Feng's policy at n_f = 1."""

import pytest

from tests.eval_modules import load_benchmark

bound = load_benchmark("ch4_optimality_bound")


def test_feng_policy_is_bayes_optimal_at_nf1_and_dominated_at_nf3():
    # At n_f = 1 the only saving V* has over Feng's policy is the truncation's end effect (V* plays
    # for the horizon): it shrinks with the unfinished mass, 0.27 at H = 12, 1e-2 at 16, 6e-6 at 25.
    short = bound.bound_row(1.0, horizon=16, max_entries=500_000)
    one = bound.bound_row(1.0, horizon=25, max_entries=500_000)
    assert one["max_saving_vs_det"] < 1e-4 and one["max_saving_vs_det"] < short["max_saving_vs_det"] / 100
    assert one["unfinished_det"] < 1e-6
    assert one["max_saving_vs_sto"] > 1.0
    three = bound.bound_row(3.0, horizon=12, max_entries=200_000)
    assert three["V_star"] == pytest.approx(-230.938, abs=1e-3)  # the uav_h12 value of the regret study
    assert three["max_saving_vs_det"] > 1.0 and three["V_det"] > three["V_sto"]
