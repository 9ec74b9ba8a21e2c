"""hybridsa.experiments.hundredth: paired difference, TOST margin and step-weighted decision time, worked by hand."""

import json

import pytest

from hybridsa.experiments import hundredth
from hybridsa.experiments import hundredth_points as points
from tests.eval_modules import load_benchmark


def _row(ret, steps=1, sec=0.0, sims=0.0):
    return {
        "return": str(ret),
        "steps": str(steps),
        "mean_decision_seconds": str(sec),
        "simulations": str(sims),
        "failed": "False",
        "engine": "compiled",
        "setting": json.dumps({}),
    }


def test_compare_by_hand():
    a = {s: _row(r) for s, r in enumerate([-99.0, -100.0, -101.0, -100.0])}
    b = {s: _row(r) for s, r in enumerate([-100.0, -100.0, -100.0])}  # seed 3 unpaired
    c = hundredth.compare(a, b, 0.02)
    # differences 1, 0, -1: mean 0, sd 1, sem 1/sqrt(3); margin 0.02 * 100 = 2
    assert c["n"] == 3 and c["mean"] == pytest.approx(0.0) and c["margin"] == pytest.approx(2.0)
    assert c["ci95"][1] == pytest.approx(4.302653 / 3**0.5, rel=1e-5)
    # t = 2 / (1/sqrt 3) = 3.464 on 2 df: one-sided p = 0.0371 < 0.05 on each side
    assert c["tost"]["p"] == pytest.approx(0.03709, abs=2e-4) and c["tost"]["equivalent"]
    assert c["non_inferior"] and not c["a_better"] and not c["b_better"]


def test_compare_detects_a_loss_beyond_the_margin():
    a = {s: _row(r) for s, r in enumerate([-110.0, -111.0, -109.0])}
    b = {s: _row(-100.0) for s in range(3)}
    c = hundredth.compare(a, b, 0.02)
    assert c["b_better"] and not c["non_inferior"] and not c["tost"]["equivalent"]


def test_describe_drops_the_first_episode_and_weights_by_steps():
    rows = {
        0: _row(1.0, steps=2, sec=5.0, sims=10.0),  # warm-up: dropped from the times
        1: _row(2.0, steps=1, sec=0.004, sims=100.0),
        2: _row(3.0, steps=3, sec=0.002, sims=100.0),
    }
    d = hundredth.describe(rows)
    assert d["n"] == 3 and d["mean"] == pytest.approx(2.0) and d["mean_steps"] == pytest.approx(2.0)
    assert d["decision_seconds"] == pytest.approx((0.004 + 3 * 0.002) / 4)
    assert d["simulations_per_second"] == pytest.approx(100.0 / 0.0025)


def test_points_read_a_comparison_from_its_own_file_or_another(tmp_path, monkeypatch):
    """hybridsa.experiments.hundredth_points: (a, b) reads the domain's file, (stem, a, b) the stem's; a missing pair is named."""

    def comp(a, b, mean):
        return {"a": a, "b": b, "mean": mean, "ci95": [mean - 1, mean + 1], "n": 7, "margin": 0.5}

    (tmp_path / "dom_paired.json").write_text(json.dumps({"comparisons": [comp("g", "p", 1.0)]}))
    (tmp_path / "dom_more_paired.json").write_text(json.dumps({"comparisons": [comp("gt", "pt", 2.0)]}))
    monkeypatch.setattr(
        points, "SELECT", {("dom", "D"): {"hundredth": ("g", "p"), "equal_time": ("dom_more", "gt", "pt")}}
    )
    assert points.main(["--dir", str(tmp_path)]) == 0
    out = json.loads((tmp_path / "points.json").read_text())
    assert [r["mean"] for r in out["hundredth"]] == [1.0] and [r["mean"] for r in out["equal_time"]] == [2.0]
    assert out["margins"] == {"D": 0.5}
    monkeypatch.setattr(points, "SELECT", {("dom", "D"): {"equal_time": ("dom_more", "g", "p")}})
    with pytest.raises(SystemExit, match="dom_more_paired.json: no comparison g - p"):
        points.main(["--dir", str(tmp_path)])


def test_guided_overhead_benchmark_times_both_planners(tmp_path):
    """benchmarks/speed/guided_overhead.py builds the guided and pure rows of a hundredth experiment and times them."""
    overhead = load_benchmark("guided_overhead")
    out = tmp_path / "o.json"
    assert overhead.main(["--domains", "sa_simplex", "--reps", "3", "--per-planner", "2", "--out", str(out)]) == 0
    (row,) = json.loads(out.read_text())["rows"]
    assert row["domain"] == "sa_simplex" and row["guided_ms"] > 0 and row["pure_ms"] > 0
    assert row["ratio"] == pytest.approx(row["guided_ms"] / row["pure_ms"])
    # --episodes: whole interleaved episodes, as the eval harness runs them
    assert (
        overhead.main(["--domains", "uav_continuous_wide6", "--sims", "3", "--episodes", "2", "--out", str(out)]) == 0
    )
    (row,) = json.loads(out.read_text())["rows"]
    assert row["episodes"] == 2 and row["guided_ms"] > 0 and row["pure_ms"] > 0
