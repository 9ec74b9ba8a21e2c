"""The 1/100 judgement against a share of the headroom, with a control that must fail."""

import json

import numpy as np

from hybridsa.experiments.hundredth_headroom import judge


def _rows(guided, small, large):
    out = []
    for name, budget, rets in (("g", 100, guided), ("s", 100, small), ("l", 10000, large)):
        out += [
            {"planner": name, "setting": json.dumps({"budget": budget}), "seed": str(i), "return": repr(float(r))}
            for i, r in enumerate(rets)
        ]
    return out


def _judge(guided, small, large):
    return judge(_rows(guided, small, large), "g@budget=100", "s@budget=100", "l@budget=10000")


def test_guided_level_with_the_large_budget_and_a_real_headroom_is_non_inferior():
    rng = np.random.default_rng(0)
    base = rng.normal(-100.0, 10.0, 400)
    r = _judge(base + rng.normal(0, 0.2, 400), base - 20.0 + rng.normal(0, 2, 400), base)
    assert r["headroom"] > 19 and abs(r["margin"] - 0.02 * r["headroom"]) < 1e-12
    assert r["verdict"] == "non-inferior" and r["control"]["p"] > 0.5


def test_without_headroom_the_control_passes_and_the_row_cannot_tell():
    rng = np.random.default_rng(1)
    base = rng.normal(-100.0, 10.0, 400)
    # pure search at 100 does as well as at 10^4 (here 1 better): the control passes the margin, so no guided row can
    # show anything, however close to pure @10^4 it is
    r = _judge(base + rng.normal(0, 0.2, 400), base + 1.0 + rng.normal(0, 0.2, 400), base)
    assert r["control"]["p"] < 0.05
    assert r["verdict"] == "cannot tell"
    r = _judge(base, base, base)  # identical arms: margin 0, nothing passes
    assert r["margin"] == 0 and r["verdict"] == "not shown"


def test_guided_far_below_is_worse():
    rng = np.random.default_rng(2)
    base = rng.normal(-100.0, 10.0, 400)
    r = _judge(base - 10.0 + rng.normal(0, 1, 400), base - 20.0, base)
    assert r["verdict"] == "worse" and r["guided"]["hi"] < -r["margin"]
