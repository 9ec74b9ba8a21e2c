"""benchmarks/chapters/ch5_likelihood_sharpness.py on tiny cases: one episode's rows, the grid reference, the summary."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybridsa.domains.grid5 import make_grid5_hard_problem
from hybridsa.domains.seagrid import make_seagrid_field_problem
from tests.eval_modules import load_benchmark

B = load_benchmark("ch5_likelihood_sharpness")


def test_seed_belief_blocks_follow_the_planner_configs():
    g, pf = B.planner_belief_block("bamcp_g_thesis"), B.planner_belief_block("bamcp_pf_thesis")
    assert g["kind"] == "weighted" and g["on_deprivation"] == "keep"  # the seed's BAMCP-G: no reinvigoration
    assert pf["kind"] == "filter" and pf["jitter"] == 0.01 and pf["jitter_scale"] == "var"
    assert B.planner_belief_block("bamcp") is None  # the exact prior
    names = [p for p, _ in B.particle_configs((10, 30))]
    assert names == ["g10", "g30", "pf10", "pf30"]


def test_grid_values_match_the_polynomials():
    grid = B.Grid(16)
    m = make_seagrid_field_problem("ripple").model
    th = np.stack(np.meshgrid(grid.t, grid.t, indexing="ij"), axis=-1).reshape(-1, 2)
    row = m.rows[(6 * 17 + 8, 0)]  # the centre channel, north: degree 12 in θ_v
    for p in row.values():  # FactoredPoly rows
        assert np.allclose(grid.values(p).ravel(), p(th), atol=1e-10)
    dense = make_grid5_hard_problem().model.rows[(0, 1)]  # Grid5: dense bilinear rows
    for p in dense.values():
        assert np.allclose(grid.values(p).ravel(), p(th), atol=1e-12)


@pytest.mark.parametrize("field", ["seagrid_ripple", "grid5_hard"])
def test_one_short_episode_rows(field):
    problem = B.domain_problem(field)
    rows = B.episode_rows(problem, field, seed=3, ms=(10,), grid=B.Grid(32), max_steps=2)
    assert 1 <= len(rows) <= 3 and [r["t"] for r in rows] == list(range(len(rows)))
    first, last = rows[0], rows[-1]
    assert first["g10_ess"] == pytest.approx(10.0) and first["pf10_ess"] == 10.0 and first["g10_near_tv"] is None
    assert first["ref_var"] == pytest.approx(1 / 6, abs=1e-3)  # uniform prior on the grid (1/12 per axis)
    assert first["exact_var"] == pytest.approx(1 / 6, abs=1e-12)
    assert last["done"] == 1 and all(r["done"] == 0 for r in rows[:-1])
    # θ is the episode runner's for seed 3: default_rng([3, 0])
    from hybridsa.types import make_rngs

    want = problem.sample_hidden(make_rngs(np.random.default_rng([3, 0]))[0])
    assert [first["theta_0"], first["theta_1"]] == pytest.approx(want)
    for r in rows[1:]:
        assert 1.0 <= r["g10_ess"] <= 10.0 and 0.0 < r["pf10_ess"] <= 10.0 + 1e-9
        assert 0.0 <= r["g10_near_tv"] <= 1.0 and r["g10_depr"] == 0
        assert r["g10_nearest"] == first["g10_nearest"]  # BAMCP-G's samples are fixed
    if field == "grid5_hard":  # no degree cap: the exact belief is the grid's posterior
        assert max(r["exact_tv"] for r in rows) < 1e-9
        assert last["exact_var"] == pytest.approx(last["ref_var"], abs=2e-3)


def test_summary_and_markdown_on_two_tiny_episodes():
    problem = make_seagrid_field_problem("strait")
    by_seed = {s: B.episode_rows(problem, "strait", s, (10,), B.Grid(16), max_steps=3) for s in (0, 1)}
    summ = B.summarise(by_seed, (10,))
    assert summ["at"]["0"]["g10_ess"]["median"] == pytest.approx(10.0) and summ["at"]["0"]["g10_ess"]["n"] == 2
    assert summ["at"]["40"]["ref_var"] == {"n": 0}  # no episode reached t = 40
    c = summ["collapse"]["g10_ess_collapsed"]
    assert c["episodes"] == 2 and (c["median_t"] is None or math.isfinite(c["median_t"]))
    md = B.markdown({"results": [{"field": "strait", "policy": "clairvoyant", "episodes": 2, "summary": summ}]}, (10,))
    assert "`strait`, clairvoyant policy" in md and "| 0 | 2 |" in md


def test_quick_run_writes_the_rows_and_the_summary(tmp_path):
    import csv
    import gzip
    import json

    B.main(["--quick", "--fields", "grid5_hard", "--policy", "clairvoyant", "--out", str(tmp_path)])
    summ = json.loads((tmp_path / "ch5_likelihood_sharpness_quick.json").read_text())
    assert {"commit", "date", "loadavg_start", "loadavg_end", "seconds", "command"} <= set(summ)
    assert [(r["policy"], r["field"], r["episodes"]) for r in summ["results"]] == [("clairvoyant", "grid5_hard", 2)]
    with gzip.open(tmp_path / "ch5_likelihood_sharpness_quick.csv.gz", "rt") as f:
        rows = list(csv.DictReader(f))
    assert rows and list(rows[0])[:3] == ["seed", "field", "policy"] and {r["seed"] for r in rows} == {"0", "1"}
    assert "`grid5_hard`, clairvoyant policy" in (tmp_path / "ch5_likelihood_sharpness_quick.md").read_text()
