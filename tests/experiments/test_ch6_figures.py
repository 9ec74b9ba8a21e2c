"""Ch.6 Fig. 3 panels and the findings check: paired differences by hand, verdict rules."""

import json

import pytest

from tests.eval_modules import load_eval_module

_panels = load_eval_module("ch6_panels")
draw_panels, findings, findings_markdown, judge, paired_differences, rejudge_markdown = (
    _panels.draw_panels,
    _panels.findings,
    _panels.findings_markdown,
    _panels.judge,
    _panels.paired_differences,
    _panels.rejudge_markdown,
)


def _row(planner, nt, seed, ret):
    return {"planner": planner, "setting": json.dumps({"budget": 10, "n_t": nt}), "seed": seed, "return": ret}


def test_paired_differences_and_verdicts(tmp_path):
    rows = [_row("ba_momdp", 2, s, r) for s, r in enumerate([-300.0, -360.0, -420.0])]
    rows += [_row("cont_momdp_nt", 2, s, r) for s, r in enumerate([-240.0, -300.0, -420.0])]
    rows.append(_row("cont_momdp_nt", 2, 7, -60.0))  # unpaired: ignored
    m, lo, hi, n = paired_differences(rows, "cont_momdp_nt", "ba_momdp")[2.0]
    # differences 60, 60, 0: mean 40, sd 34.64, t_{0.975, 2} = 4.303 -> half-width 86.06
    assert (m, n) == (40.0, 3)
    assert hi - m == pytest.approx(4.302653 * 34.641016 / 3**0.5, rel=1e-5) and m - lo == pytest.approx(hi - m)
    assert judge(">", lo, hi, m) == "same sign, not significant"
    assert judge(">", 1.0, 5.0, 3.0) == "reproduced" and judge(">", -5.0, -1.0, -3.0) == "not reproduced"
    # "similar" needs a passed TOST, not an interval that contains 0
    assert judge("~", lo, hi, m, n).startswith("not shown") and judge("~", 1.0, 5.0, 3.0, 250) == "not reproduced"
    assert judge("~", -2.0, 2.0, 0.0, 250) == "reproduced" and judge("~", -2.0, 2.0, 0.0) == "not shown"
    first = findings(rows)[0]
    assert first["points"][0]["n_t"] == 2 and first["verdict"] == "not shown"  # same sign, interval contains 0
    summary = {
        "rows": [
            {"planner": p, "setting": {"budget": 10, "n_t": 2}, "mean": -300.0, "ci95_low": -320.0, "ci95_high": -280.0}
            for p in ("ba_momdp", "cont_momdp_nt", "cont_momdp_n2")
        ]
    }
    paths = draw_panels(summary, tmp_path)
    assert [p.name for p in paths] == [f"ch6_uav_fig3{t}.png" for t in "abc"]
    assert all(p.stat().st_size > 1000 for p in paths)


def test_rejudge_round_trips_a_findings_table():
    rows = [
        _row(p, nt, s, -300.0 - 10 * s - (5.0 if p == "ba_momdp" else 0.0) + (s % 3))
        for p in ("ba_momdp", "cont_momdp_nt", "cont_momdp_n2", "cont_momdp_n9")
        for nt in range(2, 10)
        for s in range(30)
    ]
    text = findings_markdown(findings(rows))
    assert findings_markdown(rejudge_markdown(text)) == text
