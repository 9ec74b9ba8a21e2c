"""The run directory of an eval: one writer, no episode counted twice, fingerprints of config and checkpoint
content, workers capped, results files readable, and the zero-regret rule."""

import fcntl
import json
import logging
import os
import stat
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

from hybridsa.experiments import run as run_module
from hybridsa.experiments.cli import report
from hybridsa.experiments.config import register_configs
from hybridsa.experiments.fingerprint import check_fingerprint, checkpoint_hashes, config_fingerprint
from hybridsa.experiments.results import COLUMNS, EpisodesFile, atomic_write_text, summarise
from hybridsa.experiments.run import run, smallest_zero_regret_budget, worker_count
from hybridsa.experiments.run_lock import LOCK_NAME, RunDirInUse, lock_run_dir
from hybridsa.runs.validate import ConfigError

CONF = str(Path(__file__).resolve().parents[2] / "conf")
register_configs()
QUICK = ["eval.episodes=2", "planner.budget=[10]", "eval.progress=false"]


def compose_eval(overrides=()):
    with initialize_config_dir(version_base="1.3", config_dir=CONF):
        return compose("eval", overrides=list(overrides))


def a_row(seed=0, ret=1.5, seconds=0.01, planner="pomcp"):
    row = dict.fromkeys(COLUMNS, "0")
    row.update(
        experiment="tiger",
        domain="tiger",
        planner=planner,
        belief="CategoricalBelief",
        setting='{"budget":10}',
        seed=seed,
        steps=10,
        failed=False,
        engine="python",
        mean_decision_seconds=seconds,
        simulations=10.0,
        update_seconds=0.0,
        sampling_seconds=0.0,
    )
    row["return"] = ret
    return row


# ----- item 1: one writer per directory; no episode counted twice -----


def test_a_run_into_a_locked_directory_is_refused_naming_it_and_the_holder(tmp_path):
    # run() opens the lock file again: flock refuses that open file like another process's
    with lock_run_dir(tmp_path), pytest.raises(RunDirInUse, match=rf"{tmp_path} is in use .*pid {os.getpid()}"):
        run(compose_eval(QUICK), tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == [LOCK_NAME]  # nothing else written
    run(compose_eval(QUICK), tmp_path)  # released: the directory is usable again


def test_the_lock_is_held_for_the_whole_run(tmp_path, monkeypatch):
    real = run_module.episode_row
    held = []

    def probe(*job):
        with open(tmp_path / LOCK_NAME) as f:
            try:
                fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
                held.append(False)
                fcntl.flock(f, fcntl.LOCK_UN)
            except BlockingIOError:
                held.append(True)
        return real(*job)

    monkeypatch.setattr(run_module, "episode_row", probe)
    run(compose_eval(QUICK), tmp_path)
    assert held and all(held)


def test_duplicated_rows_are_counted_once_with_a_warning(tmp_path):
    """Defect: a resume into a directory two runs had written reported n = 80 for 40 episodes."""
    path = tmp_path / "episodes.csv"
    f = EpisodesFile(path)
    for seed in range(3):
        f.append(a_row(seed))
    lines = path.read_text().splitlines(keepends=True)
    text = "".join(lines + [ln.replace("0.01", "0.02") for ln in lines[1:]])  # the second run's copies
    path.write_text(text)
    with pytest.warns(UserWarning, match="3 duplicated episode rows"):
        f = EpisodesFile(path)
    assert f.duplicates == 3 and len(f.rows) == 3
    assert path.read_text() == text  # the file is kept as it is
    assert [r["n"] for r in summarise(f.rows, "tiger")["rows"]] == [3]
    with pytest.raises(ValueError, match="already"):
        f.append(a_row(0))


def test_summarise_refuses_the_same_episode_twice():
    with pytest.raises(ValueError, match="appears twice"):
        summarise(_typed_rows([0, 0]), "tiger")


def _typed_rows(seeds):
    from hybridsa.experiments.results import _typed

    return [_typed({c: str(v) for c, v in a_row(s).items()}) for s in seeds]


def test_a_resume_into_a_directory_with_duplicates_reports_each_episode_once(tmp_path):
    cfg = compose_eval(QUICK)
    run(cfg, tmp_path)
    path = tmp_path / "episodes.csv"
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(lines + lines[1:]))
    with pytest.warns(UserWarning, match="duplicated"):
        summary = run(cfg, tmp_path)
    assert {r["n"] for r in summary["rows"]} == {2}


# ----- item 2: checkpoint content is fingerprinted -----


def guided(tmp_path, net: Path):
    return compose_eval(["experiment=guided_vs_pure", f"checkpoint={net}", *QUICK])


def test_a_swapped_checkpoint_is_refused_naming_the_file(tmp_path):
    """Defect: the fingerprint held the checkpoint's path, so swapping the file mixed two nets."""
    net, out = tmp_path / "net.pt", tmp_path / "run"
    net.write_bytes(b"the first net")
    out.mkdir()
    cfg = guided(tmp_path, net)
    hashes = checkpoint_hashes(cfg)
    assert {"planner.factory.checkpoint", "baselines.net_greedy.factory.checkpoint"} <= {
        k for row in hashes.values() for k in row
    }
    check_fingerprint(cfg, out)
    EpisodesFile(out / "episodes.csv").append(a_row(planner="pomcp_guided"))
    check_fingerprint(cfg, out)  # same content: resumes
    net.write_bytes(b"another net, same name")
    with pytest.raises(ValueError, match=rf"(?s)other checkpoint content.*planner.factory.checkpoint = {net}"):
        check_fingerprint(cfg, out)


def test_a_fingerprint_from_before_checkpoint_hashes_is_upgraded(tmp_path, caplog):
    net = tmp_path / "net.pt"
    net.write_bytes(b"net")
    cfg = guided(tmp_path, net)
    (tmp_path / "config_fingerprint.yaml").write_text(config_fingerprint(cfg))
    EpisodesFile(tmp_path / "episodes.csv").append(a_row(planner="pomcp_guided"))
    with caplog.at_level(logging.WARNING):
        check_fingerprint(cfg, tmp_path)
    assert "cannot be checked" in caplog.text
    assert "checkpoint_sha256" in (tmp_path / "config_fingerprint.yaml").read_text()
    net.write_bytes(b"swapped")
    with pytest.raises(ValueError, match="other checkpoint content"):
        check_fingerprint(cfg, tmp_path)


def test_a_missing_checkpoint_is_a_config_error_before_anything_is_written(tmp_path):
    cfg = guided(tmp_path, tmp_path / "no_such_net.pt")
    with pytest.raises(ConfigError, match=r"planner.factory.checkpoint: checkpoint '.*no_such_net.pt'"):
        run(cfg, tmp_path / "run")
    assert not (tmp_path / "run").exists()


def test_configs_without_checkpoints_keep_their_fingerprint_format(tmp_path):
    cfg = compose_eval(QUICK)
    assert checkpoint_hashes(cfg) == {}
    check_fingerprint(cfg, tmp_path)
    assert (tmp_path / "config_fingerprint.yaml").read_text() == config_fingerprint(cfg)


# ----- item 3: a run that wrote no episode can be re-run with another config -----


def test_a_run_that_failed_before_its_first_episode_can_be_rerun_with_a_new_config(tmp_path, monkeypatch):
    """Defect: the corrected command was refused ("holds episodes of a different config")."""

    def fail(*job):
        raise RuntimeError("the first episode failed")

    monkeypatch.setattr(run_module, "episode_row", fail)
    with pytest.raises(RuntimeError, match="first episode"):
        run(compose_eval(QUICK), tmp_path)
    assert (tmp_path / "config_fingerprint.yaml").exists()
    monkeypatch.undo()
    fixed = compose_eval(QUICK + ["planner.settings.exploration=3.0"])
    run(fixed, tmp_path)
    assert (tmp_path / "config_fingerprint.yaml").read_text() == config_fingerprint(fixed)
    with pytest.raises(ValueError, match="different config"):  # episodes now: a change is refused again
        run(compose_eval(QUICK), tmp_path)


# ----- item 4: workers capped -----


def test_workers_are_capped_at_the_cpus_and_the_jobs(caplog):
    """Defect: eval.workers=1000 started one process (~250 MB) per queued episode."""
    with caplog.at_level(logging.WARNING):
        assert worker_count(1000, 8, cpus=2) == 2
    assert "eval.workers=1000 capped at 2" in caplog.text
    assert worker_count(4, 3, cpus=16) == 3
    assert worker_count(1, 0, cpus=4) == 1
    caplog.clear()
    assert worker_count(2, 10, cpus=4) == 2 and not caplog.text


def test_run_starts_no_more_workers_than_cpus(tmp_path, monkeypatch):
    started = []

    def serial(jobs, workers):
        started.append(workers)
        return (run_module.episode_row(*job) for job in jobs)

    monkeypatch.setattr(run_module, "_parallel_rows", serial)
    monkeypatch.setattr(run_module, "available_cpus", lambda: 2)
    run(compose_eval(QUICK + ["eval.workers=1000"]), tmp_path)
    assert started == [2]


# ----- item 7: results files get the mode a plain open() gives -----


def test_results_files_are_readable_like_episodes_csv(tmp_path):
    """Defect: summary.json and config_fingerprint.yaml were 0600 (mkstemp), episodes.csv 0644."""
    old = os.umask(0o022)
    try:
        run(compose_eval(QUICK), tmp_path)
        modes = {p.name: stat.S_IMODE(p.stat().st_mode) for p in tmp_path.iterdir()}
        assert modes["summary.json"] == modes["config_fingerprint.yaml"] == modes["episodes.csv"] == 0o644
        os.umask(0o027)
        atomic_write_text(tmp_path / "new.txt", "x")
        assert stat.S_IMODE((tmp_path / "new.txt").stat().st_mode) == 0o640
        (tmp_path / "summary.json").chmod(0o664)  # a replaced file keeps its mode, as open("w") would
        atomic_write_text(tmp_path / "summary.json", "{}")
        assert stat.S_IMODE((tmp_path / "summary.json").stat().st_mode) == 0o664
    finally:
        os.umask(old)


# ----- item 9: zero regret is the README's non-inferiority decision -----


def regret_summary(*points):
    """A summary with V* = 10 and one pomcp row per (budget, regret, half-width, n)."""
    rows = [
        {
            "planner": "pomcp",
            "domain": "tiger",
            "setting": {"budget": b},
            "n": n,
            "mean": 10 - reg,
            "regret": reg,
            "regret_ci95_low": reg - hw,
            "regret_ci95_high": reg + hw,
            "reference_value": 10.0,
            "ci95_low": 10 - reg - hw,
            "ci95_high": 10 - reg + hw,
        }
        for b, reg, hw, n in points
    ]
    return {
        "experiment": "regret",
        "rows": rows,
        "reference": [{"domain": "tiger", "setting": {}, "value": 10.0, "entries": 1}],
    }


def test_an_interval_containing_zero_is_not_zero_regret():
    """Defect: regret 232 at n = 2 (interval +-1000, containing 0) was reported as zero regret."""
    summary = regret_summary((10, 232.0, 1000.0, 2), (100, 0.05, 0.5, 40), (1000, 0.01, 0.05, 400))
    assert smallest_zero_regret_budget(summary, "pomcp", "tiger") == 1000  # margin 0.2: 100's interval too wide
    assert smallest_zero_regret_budget(regret_summary((10, 232.0, 1000.0, 2)), "pomcp") is None


def test_the_printout_states_the_margin(capsys):
    cfg = compose_eval(QUICK)
    summary = regret_summary((1000, 0.01, 0.05, 400))
    report(cfg, summary, "OUT")
    line = capsys.readouterr().out.strip().splitlines()[-1]
    assert line.startswith("smallest_zero_regret_budget[tiger]=1000") and "2 % of |V*| = 0.2" in line, line


def test_summary_regret_rows_feed_the_rule(tmp_path):
    summary = run(compose_eval(QUICK), tmp_path)
    assert smallest_zero_regret_budget(summary, "pomcp", "tiger") is None  # 2 episodes show nothing
    assert json.loads((tmp_path / "summary.json").read_text())["rows"]
