"""experiment=pomdp_file: POMCP (compiled) on the user's own .pomdp file against a random policy, QMDP and the exact
solver where the file is small enough; a missing path, a missing file and a malformed file are refused by name
before any run directory is written."""

from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hydra import compose, initialize_config_dir

from hybridsa.experiments.config import register_configs
from hybridsa.experiments.run import run, runnable_rows
from hybridsa.io import bundled, write_pomdp
from hybridsa.runs.validate import ConfigError, check_domain
from tests.io.test_cassandra_roundtrip import random_sparse_pomdp

ROOT = Path(__file__).resolve().parents[2]
CONF = str(ROOT / "conf")
register_configs()
QUICK = ["eval.episodes=2", "planner.budget=[20]", "eval.progress=false", "domain.factory.max_steps=4"]
MALFORMED = "discount: 0.9\nvalues: reward\nstates: 2\nactions: 2\nobservations: 2\nT: 0 : 0 : 0 0.5\nbogus line\n"


def compose_file(path, *overrides):
    with initialize_config_dir(version_base="1.3", config_dir=CONF):
        extra = [] if path is None else [f"domain.factory.path={path}"]
        return compose("eval", overrides=["experiment=pomdp_file", *extra, *QUICK, *overrides])


def rows_of(out: Path) -> list[dict]:
    with open(out / "episodes.csv") as f:
        return list(csv.DictReader(f))


def test_a_small_file_runs_pomcp_compiled_beside_random_qmdp_and_exact(tmp_path):
    path = tmp_path / "tiger.pomdp"
    path.write_text(bundled("tiger.pomdp").read_text())
    cfg = compose_file(path)
    assert set(cfg.baselines) == {"random", "qmdp", "exact"}  # none of Tiger's hand-written baselines
    summary = run(cfg, tmp_path / "run")
    assert "skipped" not in summary
    rows = rows_of(tmp_path / "run")
    assert {r["planner"] for r in rows} == {"pomcp", "random", "qmdp", "exact"}
    assert {r["engine"] for r in rows if r["planner"] == "pomcp"} == {"compiled"}
    assert {r["belief"] for r in rows} == {"CategoricalBelief"}  # a small file is read densely


def test_a_large_file_skips_the_exact_solver_with_the_reason(tmp_path):
    """A 40-state file is over the exact solver's guard (16 states): its row is skipped and said so; the sparse
    model runs compiled, and QMDP runs on it."""
    m = random_sparse_pomdp(np.random.default_rng(0), X=40, A=3, Z=4)
    path = write_pomdp(tmp_path / "forty.pomdp", m)
    cfg = compose_file(path, "+domain.factory.form=sparse")
    _, unfit = runnable_rows(cfg)
    assert [(key, reason) for key, _, reason in unfit] == [("baselines.exact", "40 states, over max_states=16")]
    summary = run(cfg, tmp_path / "run")
    assert [s["row"] for s in summary["skipped"]] == ["baselines.exact"]
    rows = rows_of(tmp_path / "run")
    assert {r["planner"] for r in rows} == {"pomcp", "random", "qmdp"}
    assert {r["engine"] for r in rows if r["planner"] == "pomcp"} == {"compiled"}
    assert {r["belief"] for r in rows} == {"SparseCategoricalBelief"}


def test_the_exact_guard_also_refuses_a_belief_tree_that_does_not_fit(tmp_path):
    """Few states but a belief tree over max_entries: the guard tries the solve and skips the row, naming why."""
    m = random_sparse_pomdp(np.random.default_rng(1), X=6, A=3, Z=4)
    path = write_pomdp(tmp_path / "six.pomdp", m)
    cfg = compose_file(path, "domain.factory.max_steps=8", "baselines.exact.factory.max_entries=500")
    _, unfit = runnable_rows(cfg)
    assert len(unfit) == 1 and unfit[0][0] == "baselines.exact"
    assert "exceeds max_entries=500" in unfit[0][2]


def test_in_process_a_missing_path_or_file_is_a_config_error_before_anything_is_written(tmp_path):
    with pytest.raises(ConfigError, match=r"domain.factory.path: missing; the domain 'pomdp_file' needs it"):
        run(compose_file(None), tmp_path / "run")
    missing = tmp_path / "no_such.pomdp"
    with pytest.raises(ConfigError, match=rf"domain.factory.path: no such .pomdp file: {missing}"):
        run(compose_file(missing), tmp_path / "run")
    bad = tmp_path / "bad.pomdp"
    bad.write_text(MALFORMED)
    with pytest.raises(ConfigError, match=rf"domain.factory.path: {bad}:line 7: .*'bogus'"):
        check_domain(compose_file(bad))
    assert not (tmp_path / "run").exists()


def evaluate(tmp_path, *overrides):
    """``python eval/evaluate.py experiment=pomdp_file ...`` into ``tmp_path / "run"``, from ``tmp_path``."""
    cmd = [
        sys.executable,
        str(ROOT / "eval" / "evaluate.py"),
        "experiment=pomdp_file",
        f"hydra.run.dir={tmp_path / 'run'}",
        *overrides,
    ]
    return subprocess.run(cmd, check=False, cwd=tmp_path, capture_output=True, text=True, timeout=240)


@pytest.mark.parametrize("case", ["no path", "no file", "malformed"])
def test_the_command_refuses_a_bad_path_naming_it_and_leaves_no_run_directory(tmp_path, case):
    bad = tmp_path / "bad.pomdp"
    bad.write_text(MALFORMED)
    overrides, expect = {
        "no path": ([], "config error: domain.factory.path: missing"),
        "no file": (["domain.factory.path=gone.pomdp"], f"no such .pomdp file: gone.pomdp ({tmp_path / 'gone.pomdp'})"),
        "malformed": ([f"domain.factory.path={bad}"], f"domain.factory.path: {bad}:line 7: "),
    }[case]
    proc = evaluate(tmp_path, *overrides)
    assert proc.returncode != 0
    assert expect in proc.stderr, proc.stderr
    assert not (tmp_path / "run").exists()
    assert not (tmp_path / "outputs").exists()


def test_the_command_runs_on_a_file(tmp_path):
    path = tmp_path / "tiger.pomdp"
    path.write_text(bundled("tiger.pomdp").read_text())
    proc = evaluate(tmp_path, f"domain.factory.path={path}", *QUICK)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert {r["engine"] for r in rows_of(tmp_path / "run") if r["planner"] == "pomcp"} == {"compiled"}
