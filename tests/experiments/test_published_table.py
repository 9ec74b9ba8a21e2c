"""docs/standard_problems.md's 1 s per step table is what the committed episodes give."""

import gzip
import json
import shutil
from pathlib import Path

from hybridsa.experiments import published_table as pt

ROOT = Path(__file__).resolve().parents[2]


def test_the_docs_table_equals_the_rendered_one():
    assert pt.section((ROOT / pt.DOC).read_text()) == pt.render(ROOT)


def test_a_run_enters_the_table_with_its_interval_and_target(tmp_path):
    folder = tmp_path / "results/standard_problems/published_1s/rocksample_7_8"
    folder.mkdir(parents=True)
    lines = ["planner,setting,seed,return,simulations"]
    lines += [
        f"pomcp_published,{json.dumps(json.dumps({'budget': 1.0}))[1:-1]},{i},{19 + i % 3},5000" for i in range(10)
    ]
    text = "\n".join(lines).replace('\\"', '""') + "\n"
    (folder / "episodes.csv.gz").write_bytes(gzip.compress(text.encode()))
    out = pt.render(tmp_path)
    row = next(line for line in out.splitlines() if line.startswith("| RockSample(7,8)"))
    assert "19.90 [" in row and "| 10 |" in row and "5,000" in row and "≥ 20: not judged (10 < 100 episodes)" in row
    # 19.9 [19.27, 20.53]: contains the target, not the published 20.71
    assert (
        "RockSample(7,8): the 95 % interval lies below published POMCP 20.71; it contains the target 20, so 10 "
        "episodes cannot separate them." in out
    )
    assert "| RockSample(11,11) | not run yet |" in out
    shutil.rmtree(folder)
    assert "| RockSample(7,8) | not run yet |" in pt.render(tmp_path)


def test_the_docs_scoreboard_equals_the_rendered_one():
    text = (ROOT / pt.DOC).read_text()
    assert pt.section(text, pt.SCORE_BEGIN, pt.SCORE_END) == pt.render_scoreboard(ROOT)


def test_the_scoreboard_reads_the_summaries_and_the_1s_episodes(tmp_path):
    folder = tmp_path / "results/standard_problems"
    folder.mkdir(parents=True)
    rows = [
        {"planner": "POMCP (compiled)", "budget": b, "mean": m, "ci95": [m - 1, m + 1], "sims_per_decision": b}
        for b, m in ((100, 8.0), (1000, 10.0))
    ]
    (folder / "scoreboard_rocksample_7_8_pomcp.json").write_text(json.dumps({"domain": "rocksample_7_8", "rows": rows}))
    out = pt.render_scoreboard(tmp_path)
    row = next(line for line in out.splitlines() if line.startswith("| RockSample(7,8)"))
    assert row.startswith("| RockSample(7,8) | 8.0 / 10.0 / - | - | - |")
    assert "| Tag | - |" in out  # nothing committed for Tag in this tree


def _episodes_gz(path: Path, rows: list[tuple[str, dict, int, float, float]]) -> None:
    """Write ``(planner, setting, seed, return, simulations)`` rows as a gzipped episodes.csv."""
    import csv
    import io

    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(["planner", "setting", "seed", "return", "simulations"])
    for planner, setting, seed, ret, sims in rows:
        w.writerow([planner, json.dumps(setting), seed, ret, sims])
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(gzip.compress(buf.getvalue().encode()))


def test_a_committed_scoreboard_run_replaces_the_summaries(tmp_path):
    folder = tmp_path / "results/standard_problems"
    folder.mkdir(parents=True)
    stale = [{"planner": "POMCP (compiled)", "budget": 100, "mean": -99.0, "ci95": [-100, -98]}]
    (folder / "scoreboard_tag_pomcp.json").write_text(json.dumps({"domain": "tag", "rows": stale}))
    rows, timed = [], []  # the equal-time rows in a second run's file (run on a quiet machine)
    for seed in range(4):
        rows += [("pomcp", {"budget": b}, seed, -b / 100 - seed, b) for b in (100, 1000)]
        timed += [("pomcp_time", {"budget": 0.05}, seed, -5.0 - seed, 3000.0)]
        timed += [("pomcp_python_time", {"budget": 0.05}, seed, -7.0 - seed, 150.0)]
        rows += [("ppo_tag", {}, seed, -20.0 + seed, 0.0), ("random", {}, seed, -50.0, 0.0)]
    _episodes_gz(folder / "scoreboard/tag/episodes.csv.gz", rows)
    _episodes_gz(folder / "scoreboard/tag/episodes_time.csv.gz", timed)
    out = pt.render_scoreboard(tmp_path)
    row = next(line for line in out.splitlines() if line.startswith("| Tag |"))
    # seeds 0-3: pomcp@100 mean -2.5, @1000 -11.5; ppo -18.5 with its t-interval (sd 1.29, t(3) 3.18: ±2.05)
    assert row.startswith("| Tag | -2.5 / -11.5 / - | 0.05 s: -6.5 (3,000 sims) vs -8.5 (150 sims) | - | - |")
    assert "| -18.5 [-20.6, -16.4] | - | -50.0 [-50.0, -50.0] |" in row  # a constant sample: zero width
    assert "older summaries" not in out  # the stale summary of Tag is not read once episodes are committed


def test_a_cell_the_harness_has_not_rerun_comes_from_the_summaries_and_says_so(tmp_path):
    folder = tmp_path / "results/standard_problems"
    folder.mkdir(parents=True)
    timed = [
        {"planner": p, "budget": 0.05, "mean": m, "ci95": [m - 1, m + 1], "sims_per_decision": n}
        for p, m, n in (("POMCP (compiled)", -16.0, 7000), ("POMCP (python)", -14.0, 400))
    ]
    (folder / "scoreboard_tag_time.json").write_text(json.dumps({"domain": "tag", "rows": timed}))
    _episodes_gz(
        folder / "scoreboard/tag/episodes.csv.gz", [("pomcp", {"budget": 100}, s, -15.0 - s, 100) for s in range(3)]
    )
    out = pt.render_scoreboard(tmp_path)
    row = next(line for line in out.splitlines() if line.startswith("| Tag |"))
    assert row.startswith("| Tag | -16.0 / - / - | 0.05 s: -16.0 (7,000 sims) vs -14.0 (400 sims) |")
    assert "Cells of Tag that the harness has not re-run yet" in out


def test_the_docs_guided_section_equals_the_rendered_one():
    text = (ROOT / pt.DOC).read_text()
    assert pt.section(text, pt.GUIDED_BEGIN, pt.GUIDED_END) == pt.render_guided(ROOT)


def test_guided_rows_pair_across_runs_on_their_common_seeds(tmp_path):
    base = tmp_path / "results/standard_problems"
    # POMCP as published on seeds 0-5, guided at 1 s on seeds 0-3 only, guided at 100 sims from the scoreboard's run
    # (whose POMCP as published rows at other budgets must not be taken for the 1 s row)
    _episodes_gz(
        base / "published_1s/tag/episodes.csv.gz",
        [("pomcp_published", {"budget": 1.0}, s, -5.0 - s, 9e5) for s in range(6)],
    )
    _episodes_gz(
        base / "published_1s/tag/episodes_guided.csv.gz",
        [("pomcp_guided", {"budget": 1.0}, s, -3.0 - s + (s % 2), 5e5) for s in range(4)],
    )
    board = [("pomcp_guided", {"budget": b}, s, -9.0 - s, b) for s in range(6) for b in (100, 1000)]
    board += [("pomcp_published", {"budget": 100}, s, -99.0, 100) for s in range(6)]
    _episodes_gz(base / "scoreboard/tag/episodes.csv.gz", board)
    got = pt.guided_points(tmp_path, "tag")
    assert got["arms"]["published_1s"]["n"] == 6 and got["arms"]["published_1s"]["mean"] == -7.5
    assert got["paired"]["guided_100"]["n"] == 6 and got["paired"]["guided_100"]["mean"] == -4.0  # constant: -9 vs -5
    assert got["paired"]["guided_1s"]["n"] == 4 and got["paired"]["guided_1s"]["mean"] == 2.5  # 2 + (0, 1, 0, 1)
    row = next(line for line in pt.render_guided(tmp_path).splitlines() if line.startswith("| Tag |"))
    assert "| -4.00 [-4.00, -4.00] (6) |" in row and "+2.50 [" in row
    assert "| RockSample(15,15) | not run yet | not run yet | not run yet | - | - |" in pt.render_guided(tmp_path)


def test_a_reading_places_the_interval_against_each_value():
    r = {"mean": -6.2, "lo": -7.3, "hi": -5.1, "n": 100}
    got = pt.reading("Tag", r, {"QMDP": -16.77, "Perseus": -6.17, "an oracle": -2.0})
    assert got == (
        "Tag: the 95 % interval lies above QMDP -16.77; it lies below an oracle -2; it contains Perseus -6.17, so "
        "100 episodes cannot separate them."
    )
    assert pt.reading("Tag", r, {"QMDP": -16.77}) == "Tag: the 95 % interval lies above QMDP -16.77."


def test_the_readme_table_equals_the_rendered_one():
    assert pt.section((ROOT / pt.README).read_text()) == pt.render(ROOT)
