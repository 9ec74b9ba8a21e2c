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
    assert "RockSample(7,8): the 95 % interval contains the target 20, so 10 episodes cannot separate them" in out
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
