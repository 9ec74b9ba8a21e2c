"""Fault injection: kill -9 an eval run and a sweep mid-way, resume, compare with an uninterrupted run.

Wall-time columns (mean_decision_seconds) differ between any two runs; every other column of
episodes.csv, sorted by (planner, setting, seed), must match exactly.
"""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from hybridsa.experiments.merge import merge_runs
from hybridsa.experiments.results import COLUMNS, TIME_COLUMNS, EpisodesFile

REPO = Path(__file__).resolve().parents[2]
EVAL = [sys.executable, str(REPO / "eval/evaluate.py")]
QUICK = ["eval.episodes=6", "planner.budget=[50,400]", "eval.progress=false"]
KEEP = [c for c in COLUMNS if c not in TIME_COLUMNS]


def canonical(csv_path: Path) -> list[tuple]:
    f = EpisodesFile(csv_path)  # drops duplicated rows on load (and counts them): none may be on disk
    assert f.duplicates == 0, "duplicated episode rows"
    rows = f.rows
    return sorted(tuple(r[c] for c in KEEP) for r in rows)


def rows_on_disk(csv_path: Path) -> int:
    return max(0, csv_path.read_text().count("\n") - 1) if csv_path.exists() else 0


def kill_when(proc: subprocess.Popen, csv_paths, min_rows: int, timeout: float = 120) -> None:
    """SIGKILL the process group once the CSVs hold ``min_rows`` rows in total."""
    t0 = time.time()
    while time.time() - t0 < timeout:
        if sum(rows_on_disk(p) for p in csv_paths()) >= min_rows:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
            return
        if proc.poll() is not None:
            raise AssertionError("the run finished before it could be killed; make it longer")
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGKILL)
    raise AssertionError("the run never wrote enough rows")


def run_ok(args, cwd):
    proc = subprocess.run(EVAL + args, cwd=cwd, capture_output=True, text=True, timeout=300, check=False)
    assert proc.returncode == 0, proc.stderr[-3000:]


def test_kill_eval_run_and_resume(tmp_path):
    full, broken = tmp_path / "full", tmp_path / "broken"
    run_ok(QUICK + [f"hydra.run.dir={full}"], tmp_path)
    proc = subprocess.Popen(
        EVAL + QUICK + [f"hydra.run.dir={broken}"],
        cwd=tmp_path,
        start_new_session=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    kill_when(proc, lambda: [broken / "episodes.csv"], min_rows=8)
    assert rows_on_disk(broken / "episodes.csv") < rows_on_disk(full / "episodes.csv")
    run_ok(QUICK + [f"hydra.run.dir={broken}"], tmp_path)  # resume
    assert canonical(broken / "episodes.csv") == canonical(full / "episodes.csv")


def test_kill_sweep_and_resume(tmp_path):
    sweep = [
        "-m",
        "hydra/launcher=joblib",
        "hydra.launcher.n_jobs=2",
        "planner.budget=50,400",
        "eval.episodes=6",
        "eval.progress=false",
    ]
    full, broken = tmp_path / "full", tmp_path / "broken"
    run_ok(sweep + [f"hydra.sweep.dir={full}"], tmp_path)
    proc = subprocess.Popen(
        EVAL + sweep + [f"hydra.sweep.dir={broken}"],
        cwd=tmp_path,
        start_new_session=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    kill_when(proc, lambda: list(broken.glob("*/episodes.csv")), min_rows=6)
    run_ok(sweep + [f"hydra.sweep.dir={broken}"], tmp_path)  # the same sweep dir: every job resumes
    merge_runs(full)
    merge_runs(broken)
    assert canonical(broken / "merged" / "episodes.csv") == canonical(full / "merged" / "episodes.csv")


def test_episodes_file_of_the_previous_version_gains_the_engine_column(tmp_path):
    """A file written before the engine column resumes: its rows get engine "python", on disk too."""
    from hybridsa.experiments.results import COLUMNS, EpisodesFile

    path = tmp_path / "episodes.csv"
    old = COLUMNS[: COLUMNS.index("engine")]
    path.write_text(
        ",".join(old)
        + "\n"
        + "e,tiger,pomcp,CategoricalBelief,{},0,1.5,10,False,0.01,100.0\n"
        + "e,tiger,pomcp,CategoricalBelief,{},1,2.5,10,Fa"
    )  # torn last row
    f = EpisodesFile(path)
    assert [r["engine"] for r in f.rows] == ["python"] and f.rows[0]["return"] == 1.5
    assert f.rows[0]["reinvigorations"] == 0 and f.rows[0]["update_seconds"] != f.rows[0]["update_seconds"]  # nan
    assert path.read_text().splitlines()[0] == ",".join(COLUMNS)
    assert EpisodesFile(path).rows[0]["engine"] == "python"  # and it reads back as the new version
