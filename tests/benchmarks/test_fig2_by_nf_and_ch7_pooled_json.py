"""benchmarks/chapters/ch4_fig2_gap_by_nf.py (collecting per-n_f runs) and ch7_pooled.py --json, worked by hand."""

import csv
import json
from pathlib import Path

import pytest

from tests.eval_modules import load_benchmark as _load

ROOT = Path(__file__).resolve().parents[2]


by_nf = _load("ch4_fig2_gap_by_nf")
pooled = _load("ch7_pooled")


def _gap_file(path, n_f, budgets):
    rows = [
        {
            "n_f": n_f,
            "budget": b,
            "episodes": 10,
            "max_saving_vs_det": 3.0,
            "pomcp_sum_gap": [1.0, 0.5, 1.5],
            "saving_vs_det": [2.0, 1.5, 2.5],
            "found_fraction": 2 / 3,
            "paired_return_vs_det": [0.1, -1.0, 1.2],
            "seconds_per_episode": 1.0,
        }
        for b in budgets
    ]
    path.write_text(json.dumps({"command": f"cmd {n_f}", "rows": rows}))
    return path


def test_collect_sorts_by_n_f_and_picks_the_budget(tmp_path):
    files = [_gap_file(tmp_path / "a.json", 7.0, [1000, 100000]), _gap_file(tmp_path / "b.json", 3.0, [100000])]
    doc = by_nf.collect(files, 100000)
    assert [p["x"] for p in doc["points"]] == [3, 7]
    assert doc["points"][0] == {"x": 3, "mean": 2.0, "lo": 1.5, "hi": 2.5, "n": 10}


def test_collect_refuses_a_missing_budget_and_a_repeated_n_f(tmp_path):
    a = _gap_file(tmp_path / "a.json", 2.0, [1000])
    with pytest.raises(ValueError, match="no row at budget 100000"):
        by_nf.collect([a], 100000)
    b, c = _gap_file(tmp_path / "b.json", 2.0, [1000]), _gap_file(tmp_path / "c.json", 2.0, [1000])
    with pytest.raises(ValueError, match="n_f = 2.0 appears twice"):
        by_nf.collect([b, c], 1000)


def test_ch7_pooled_json_is_per_robot_and_paired_on_map_and_seed(tmp_path):
    rows = []
    for m, seed, rb, rd in [(0, 11, -40.0, -80.0), (1, 12, -100.0, -100.0), (2, 13, -60.0, -140.0)]:
        rows.append(
            {"planner": "bidding", "setting": json.dumps({"budget": 400000, "map_seed": m}), "seed": seed, "return": rb}
        )
        rows.append({"planner": "dahiya_whittle", "setting": json.dumps({"map_seed": m}), "seed": seed, "return": rd})
    with open(tmp_path / "episodes.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["planner", "setting", "seed", "return"])
        w.writeheader()
        w.writerows(rows)
    doc = pooled.write_json(tmp_path, tmp_path / "out.json", "cmd")
    # 4 robots: per-robot differences 10, 0, 20 -> mean 10
    (p,) = doc["points"]
    assert p["x"] == 4 and p["n"] == 3 and p["mean"] == pytest.approx(10.0)
    bid = next(r for r in doc["pooled"] if r["planner"] == "bidding")
    assert (
        bid["mean"] == pytest.approx((-10.0 - 25.0 - 15.0) / 3)
        and json.loads((tmp_path / "out.json").read_text()) == doc
    )
