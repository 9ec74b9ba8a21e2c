"""The README findings table is what docs/findings.yaml and the committed summary files say."""

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy import stats

from hybridsa.experiments import findings
from hybridsa.experiments.findings import (
    Point,
    combine,
    point_verdict,
    readme_section,
    render,
    render_details,
    render_summary,
)

ROOT = Path(__file__).resolve().parents[2]


def test_readme_table_and_details_page_equal_the_rendered_ones():
    current = readme_section((ROOT / "README.md").read_text())
    assert current == render_summary(ROOT), "README findings table is stale: run python eval/findings_table.py --write"
    assert (ROOT / "docs/findings.md").read_text() == render_details(ROOT), "docs/findings.md is stale"


def test_readme_rows_are_one_line_each_and_link_their_details():
    rows = [line for line in render_summary(ROOT).splitlines() if line.startswith("| F")]
    assert rows and all(len(r) <= 400 for r in rows)
    details = render_details(ROOT)
    for i, row in enumerate(rows, 1):
        assert f"(docs/findings.md#f{i})" in row and f'<a id="f{i}"></a>F{i} |' in details


def _copy_sources(tmp_path: Path) -> Path:
    """A copy of the spec and every file it cites, so a test can change a number."""
    spec = yaml.safe_load((ROOT / "docs/findings.yaml").read_text())
    files = {"docs/findings.yaml"}
    for row in spec["rows"]:
        files.update(findings.cited_files(row.get("values") or {}))
    for f in files:
        (tmp_path / f).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(ROOT / f, tmp_path / f)
    return tmp_path


def test_a_changed_number_in_a_summary_file_changes_the_table(tmp_path):
    root = _copy_sources(tmp_path)
    before = render(root)
    path = root / "results/ch7/seed_budget_nav/pooled.json"
    data = json.loads(path.read_text())
    row = next(r for r in data["pooled"] if r["planner"] == "bidding")
    row["mean"] = -99.99
    path.write_text(json.dumps(data))
    after = render(root)
    assert after != before and "bidding −100.0 vs Dahiya" in after


def test_a_changed_interval_flips_the_verdict(tmp_path):
    root = _copy_sources(tmp_path)
    # bidding 1000 worse in every episode: every k's paired interval below 0
    _shift_returns(root / "results/ch7/nav_grid_wide_8000/episodes.csv.gz", "bidding", -1000.0)
    line = next(x for x in render(root).splitlines() if "general grid" in x)
    assert "k: 0/7 yes, 7 against" in line and "**partly**" not in line


def _shift_returns(path: Path, planner: str, by: float) -> None:
    """Add ``by`` to the return of every ``planner`` episode of a committed episodes.csv.gz (a test's copy)."""
    import csv
    import gzip
    import io

    rows = list(csv.DictReader(io.StringIO(gzip.decompress(path.read_bytes()).decode())))
    for r in rows:
        if r["planner"] == planner:
            r["return"] = repr(float(r["return"]) + by)
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(rows[0]))
    writer.writeheader()
    writer.writerows(rows)
    path.write_bytes(gzip.compress(buf.getvalue().encode()))


def test_a_changed_record_changes_the_table_and_a_markdown_table_is_no_source(tmp_path):
    root = _copy_sources(tmp_path)
    _shift_returns(root / "results/learned/equal_time/tiger/episodes.csv.gz", "pomcp_guided", -100.0)
    assert "domains: 1/4 yes" in render(ROOT) and "domains: 0/4 yes, 1 against" in render(root)  # Tiger flips
    with pytest.raises(ValueError, match="not a source"):
        findings.Sources(root).value({"md": "results/ch6/main/findings.md", "where": {0: "a"}, "interval": 3})


def test_point_and_combination_rule():
    assert point_verdict("better", Point(1, 2.0, 0.5, 3.5))[0] == "yes"
    assert point_verdict("better", Point(1, -2.0, -3.5, -0.5))[0] == "against"
    assert point_verdict("better", Point(1, 0.2, -1.0, 1.4))[0] == "not shown"
    assert point_verdict("better", Point(1, 0.2, None, None))[0] == "not shown"
    # equal: a narrow interval inside the margin passes TOST; a wide one around 0 does not
    assert point_verdict("equal", Point(1, 0.1, -0.4, 0.6, 500), margin=1.0)[0] == "yes"
    assert point_verdict("equal", Point(1, 0.2, -6.5, 6.9, 500), margin=4.6)[0] == "not shown"
    assert point_verdict("equal", Point(1, 6.1, 3.3, 8.9, None), margin=0.13)[0] == "against"
    # no worse by more than the margin: a better A passes, an equal one with a tight interval too
    assert point_verdict("noninferior", Point(1, 3.0, 2.1, 3.9, 500), margin=0.5)[0] == "yes"
    assert point_verdict("noninferior", Point(1, -0.1, -0.3, 0.1, 500), margin=0.5)[0] == "yes"
    assert point_verdict("noninferior", Point(1, -0.3, -0.7, 0.1, 500), margin=0.5)[0] == "not shown"
    assert point_verdict("noninferior", Point(1, -2.0, -2.5, -1.5, 500), margin=0.5)[0] == "against"
    assert combine(["yes", "yes"]) == "yes"
    assert combine(["yes", "not shown"]) == "partly"
    assert combine(["against", "not shown"]) == "no"
    assert combine(["not shown"]) == "not shown"


def test_check_cli_fails_on_a_stale_readme(tmp_path, capsys):
    import importlib.util

    spec = importlib.util.spec_from_file_location("findings_table", ROOT / "eval/findings_table.py")
    cli = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(cli)
    root = _copy_sources(tmp_path)
    readme = (ROOT / "README.md").read_text()
    (root / "README.md").write_text(readme)
    (root / "docs/findings.md").write_text((ROOT / "docs/findings.md").read_text())
    assert cli.main(["--check", "--root", str(root)]) == 0
    (root / "docs/findings.md").write_text("edited by hand\n")
    assert cli.main(["--check", "--root", str(root)]) == 1
    (root / "docs/findings.md").write_text((ROOT / "docs/findings.md").read_text())
    (root / "README.md").write_text(readme.replace("| F1 |", "| F1 (edited) |"))
    assert cli.main(["--check", "--root", str(root)]) == 1
    assert "F1 (edited)" in capsys.readouterr().out


def test_bad_specs_are_refused(tmp_path):
    src = findings.Sources(ROOT)
    with pytest.raises(KeyError):
        src.value(
            {"json": "results/ch6/main/summary.json", "list": "rows", "where": {"planner": "nope"}, "field": "mean"}
        )
    with pytest.raises(ValueError):
        src.value({"csv": "x"})
    with pytest.raises(ValueError):
        point_verdict("equal", Point(1, 0.0, -1.0, 1.0, 10))  # no margin


def _tracked_files() -> set[str] | None:
    """The repository's tracked files (None outside a git checkout)."""
    import subprocess

    out = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=False)
    return set(out.stdout.splitlines()) if out.returncode == 0 else None


def test_every_file_a_findings_row_cites_is_committed():
    """A row's numbers come from files in the repository: an ignored run directory (outputs/) or a file not added
    to git passes on the machine that made it and fails on a clean clone, so this reads git's list, not the disk."""
    from hybridsa.experiments.findings import cited_files

    tracked = _tracked_files()
    if tracked is None:
        pytest.skip("not a git checkout")
    spec = yaml.safe_load((ROOT / "docs" / "findings.yaml").read_text())
    cited = {(row["id"], path) for row in spec["rows"] for path in cited_files(row.get("values", {}))}
    assert len(cited) > 20  # the rows cite their sources at all
    missing = sorted((rid, path) for rid, path in cited if path not in tracked)
    assert not missing, f"findings rows cite files that are not committed: {missing}"
    # the control: a path that is not committed is reported
    assert "outputs/hundredth/episodes.csv" not in tracked


def _episodes_file(tmp_path: Path, returns: dict[str, list[float]]) -> str:
    """A gzipped episodes.csv with one row per (planner, seed), the returns given per planner."""
    import csv
    import gzip
    import io

    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=["planner", "setting", "seed", "return"])
    w.writeheader()
    for planner, rets in returns.items():
        for seed, r in enumerate(rets):
            w.writerow({"planner": planner, "setting": json.dumps({"budget": 100}), "seed": seed, "return": r})
    (tmp_path / "episodes.csv.gz").write_bytes(gzip.compress(buf.getvalue().encode()))
    return "episodes.csv.gz"


def test_episodes_specs_recompute_from_the_per_episode_file(tmp_path):
    rng = np.random.default_rng(3)
    base = rng.normal(10.0, 3.0, 60)
    rets = {"guided": base + 1.0 + rng.normal(0, 0.5, 60), "pure_100x": base + 1.0, "pure_same": base - 4.0}
    path = _episodes_file(tmp_path, {k: list(v) for k, v in rets.items()})
    src = findings.Sources(tmp_path)
    (p,) = src.value({"episodes": path, "paired": ["guided", "pure_100x"], "x": "dom"})
    d = rets["guided"] - rets["pure_100x"]
    half = stats.t.ppf(0.975, 59) * d.std(ddof=1) / np.sqrt(60)
    assert p.x == "dom" and p.n == 60
    assert p.mean == pytest.approx(d.mean()) and p.lo == pytest.approx(d.mean() - half)
    assert src.value({"episodes": path, "mean": "pure_same"}) == pytest.approx(rets["pure_same"].mean())
    margin = src.value({"episodes": path, "headroom": ["pure_100x", "pure_same"], "share": 0.1})
    assert margin == pytest.approx(0.1 * 5.0)
    assert src.value({"episodes": path, "paired": ["guided@budget=100", "pure_100x"]})[0].x == "all"
    with pytest.raises(KeyError):
        src.value({"episodes": path, "paired": ["guided", "nobody"]})
    with pytest.raises(KeyError):
        src.value({"episodes": path, "mean": "nobody"})
    assert "episodes.csv.gz" in findings.cited_files({"h": {"episodes": path, "mean": "guided"}})


def test_a_control_that_passes_the_margin_makes_the_point_cannot_tell():
    values = {
        "h": findings.Points([Point("a", 0.0, -0.1, 0.1, 500), Point("b", 0.0, -0.1, 0.1, 500)]),
        # the small budget against the large one: far below -margin at a, as good at b (no headroom there)
        "c": findings.Points([Point("a", -5.0, -5.5, -4.5, 500), Point("b", 0.0, -0.1, 0.1, 500)]),
    }
    f = {"claim": "noninferior", "points": "h", "margin": 0.5}
    assert findings.finding_verdict(f, values)[0] == "yes"
    verdict, account = findings.finding_verdict(dict(f, control="c"), values)
    assert verdict == "partly" and "cannot tell" in account
    values["c"] = findings.Points([Point("a", -5.0, -5.5, -4.5, 500), Point("b", -5.0, -5.5, -4.5, 500)])
    assert findings.finding_verdict(dict(f, control="c"), values)[0] == "yes"
    # one control point stands for every x; an equality claim takes a control too
    values["c"] = findings.Points([Point("all", 0.05, -0.05, 0.15, 500)])
    verdict, account = findings.finding_verdict(dict(f, claim="equal", control="c"), values)
    assert verdict == "not shown" and "cannot tell" in account
    values["c"] = findings.Points([Point("all", -5.0, -5.5, -4.5, 500)])
    assert findings.finding_verdict(dict(f, claim="equal", control="c"), values)[0] == "yes"


def test_a_pattern_gives_one_point_per_matching_planner(tmp_path):
    rng = np.random.default_rng(4)
    base = rng.normal(-30.0, 5.0, 40)
    rets = {"hp2": base, "pf_M10": base - 1.0, "pf_M500": base + 2.0 + rng.normal(0, 1, 40), "other": base}
    path = _episodes_file(tmp_path, {k: list(v) for k, v in rets.items()})
    pts = findings.Sources(tmp_path).value({"episodes": path, "paired": ["hp2", "pf_M*"]})
    assert [p.x for p in pts] == [10, 500]
    assert pts[10].mean == pytest.approx(1.0)
    assert pts[500].mean == pytest.approx(np.mean(rets["hp2"] - rets["pf_M500"]))


def test_each_cited_file_says_how_it_can_be_rechecked():
    spec = {"sources": {"derived": {"docs/x/pooled.json": "cmd"}, "transcribed": {"docs/x/old.json": "why"}}}
    assert findings.source_kind("docs/ch5/run/episodes.csv.gz", spec) == "episodes"
    assert findings.source_kind("results/ch6/budget_curve/episodes_a.csv.gz", spec) == "episodes"
    assert findings.source_kind("benchmarks/results/x.json", spec) == "benchmark"
    assert findings.source_kind("docs/x/pooled.json", spec) == "derived"
    assert findings.source_kind("docs/x/old.json", spec) == "transcribed"
    with pytest.raises(ValueError, match="sources"):
        findings.source_kind("docs/x/new_summary.json", spec)
    row = {"values": {"a": {"episodes": "e/episodes.csv"}, "b": {"json": "docs/x/old.json", "key": "k"}}}
    assert findings.data_cell(row, spec) == "in part transcribed, not recomputable"
    row["values"].pop("b")
    assert findings.data_cell(row, spec) == "recomputable"


def test_a_note_counts_points_instead_of_stating_a_number():
    values = {
        "a": findings.Points([Point(1, 1.0, 0.5, 1.5, 10), Point(2, 0.0, -1.0, 1.0, 10)]),
        "b": findings.Points([Point(1, -2.0, -3.0, -1.0, 10)]),
    }
    assert findings.count_points(values, {"count": ["a", "b"]}) == 3
    assert findings.count_points(values, {"count": ["a", "b"], "where": "above"}) == 1
    assert findings.count_points(values, {"count": ["a", "b"], "where": "below"}) == 1


def test_a_scaled_paired_spec_is_the_difference_per_unit():
    src = findings.Sources(ROOT)
    spec = {"episodes": "results/ch4/regret_uav_h12/episodes.csv.gz", "paired": ["exact", "pomcp@budget=10"]}
    (whole,) = src.value(spec)
    (quarter,) = src.value(spec | {"scale": 0.25})
    assert (quarter.mean, quarter.lo, quarter.hi) == pytest.approx((whole.mean / 4, whole.lo / 4, whole.hi / 4))
    with pytest.raises(ValueError, match="scale"):
        src.value(spec | {"scale": -1})


def test_reference_values_are_quoted_not_transcribed():
    from hybridsa.experiments.findings import data_cell, source_kind

    spec = {"sources": {"reference": {"ref.json": "the thesis"}, "transcribed": {"old.json": "episodes lost"}}}
    ours = {"episodes": "results/x/episodes.csv.gz", "paired": ["a", "b"]}
    assert source_kind("ref.json", spec) == "reference"
    assert data_cell({"values": {"r": ours, "s": {"json": "ref.json", "key": "k"}}}, spec) == "recomputable"
    row = {"values": {"r": ours, "t": {"json": "old.json", "key": "k"}}}
    assert data_cell(row, spec) == "in part transcribed, not recomputable"
    with pytest.raises(ValueError, match="sources.reference"):
        source_kind("unlisted.json", spec)
