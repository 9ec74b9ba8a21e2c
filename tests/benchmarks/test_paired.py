"""hybridsa.experiments.paired: differences on common seeds only, worked by hand."""

import json

import pytest

from hybridsa.experiments import paired as paired_mod


def _row(planner, p_d, p_m, seed, ret):
    return {"planner": planner, "setting": json.dumps({"p_d": p_d, "p_m": p_m}), "seed": str(seed), "return": str(ret)}


def test_paired_by_hand():
    rows = [_row("so", 0, 50, s, r) for s, r in enumerate([3.0, 4.0, 8.0])]
    rows += [_row("so", 0, "same", s, r) for s, r in enumerate([2.0, 4.0, 5.0, 9.0])]  # seed 3 unpaired
    rows += [_row("so", 100, 50, 0, 1.0)]  # a single pair: skipped
    (p,) = paired_mod.paired(rows, "so@p_m=50", "so@p_m=same", "p_d")
    # differences 1, 0, 3: mean 4/3, sd 1.5275, t_{0.975,2} = 4.3027
    assert p["x"] == 0 and p["n"] == 3 and p["mean"] == pytest.approx(4 / 3)
    assert p["hi"] - p["mean"] == pytest.approx(4.302653 * 1.527525 / 3**0.5, rel=1e-5)


def test_paired_without_x_pools_one_point():
    rows = [_row("g", 0, 50, s, r) for s, r in enumerate([3.0, 4.0])]
    rows += [_row("p", 0, 50, s, r) for s, r in enumerate([1.0, 1.0])]
    (p,) = paired_mod.paired(rows, "g", "p")
    assert p["x"] == "all" and p["mean"] == pytest.approx(2.5) and p["n"] == 2
