"""Ch.6 Fig. 3 panels and the paired table: paired differences by hand (the verdicts are F10's, from the episodes)."""

import json

import pytest

from tests.eval_modules import load_eval_module

_panels = load_eval_module("ch6_panels")
draw_panels, findings, findings_markdown, paired_differences = (
    _panels.draw_panels,
    _panels.findings,
    _panels.findings_markdown,
    _panels.paired_differences,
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
    first = findings(rows)[0]
    assert first["points"][0]["n_t"] == 2 and first["points"][0]["diff"] == 40.0 and "verdict" not in first
    table = findings_markdown(findings(rows))
    assert "| a | low n_t" in table and "+40.0 [" in table and "| 3 |" in table and "F10" in table
    summary = {
        "rows": [
            {"planner": p, "setting": {"budget": 10, "n_t": 2}, "mean": -300.0, "ci95_low": -320.0, "ci95_high": -280.0}
            for p in ("ba_momdp", "cont_momdp_nt", "cont_momdp_n2")
        ]
    }
    paths = draw_panels(summary, tmp_path)
    assert [p.name for p in paths] == [f"ch6_uav_fig3{t}.png" for t in "abc"]
    assert all(p.stat().st_size > 1000 for p in paths)
