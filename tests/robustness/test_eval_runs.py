"""Faults of whole eval runs, each in a subprocess as a user would meet it.

* two evals into one ``hydra.run.dir``: the second is refused by name before it writes anything;
* ``kill -9`` of the eval with worker processes running: the workers die with it;
* an output directory that cannot be written: one line naming it, not Hydra's logging traceback.
"""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from hybridsa.experiments.results import EpisodesFile
from hybridsa.experiments.run import available_cpus

REPO = Path(__file__).resolve().parents[2]
EVAL = [sys.executable, str(REPO / "eval/evaluate.py")]
# long enough to be still running when the test acts (tiger at 1000 simulations: ~0.1 s an episode)
LONG = ["eval.episodes=200", "planner.budget=[1000]", "eval.progress=false"]


def rows_on_disk(csv_path: Path) -> int:
    return max(0, csv_path.read_text().count("\n") - 1) if csv_path.exists() else 0


def wait_for(predicate, proc: subprocess.Popen, timeout: float = 120, what: str = "") -> None:
    t0 = time.time()
    while not predicate():
        if proc.poll() is not None:
            raise AssertionError(f"the run ended (rc {proc.returncode}) before {what}; make it longer")
        if time.time() - t0 > timeout:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.05)


def children(pid: int) -> list[int]:
    """PIDs whose parent is ``pid`` (read from /proc: psutil is not a dependency)."""
    out = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue
            fields = stat[stat.rfind(")") + 2 :].split()  # after "pid (comm) ": state, ppid, ...
            if int(fields[1]) == pid:
                out.append(int(entry.name))
    return out


def alive(pid: int) -> bool:
    """True while ``pid`` runs (a zombie nobody has reaped yet counts as gone)."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat[stat.rfind(")") + 2] != "Z"


def is_pool_worker(pid: int) -> bool:
    try:
        return b"spawn_main" in Path(f"/proc/{pid}/cmdline").read_bytes()
    except OSError:
        return False


def test_second_run_into_a_busy_directory_is_refused_before_it_writes(tmp_path):
    """Defect: two evals into one directory both ran every episode (400 rows, half duplicates) and exited 0."""
    out = tmp_path / "run"
    first = subprocess.Popen(
        EVAL + LONG + [f"hydra.run.dir={out}"],
        cwd=tmp_path,
        start_new_session=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        wait_for(lambda: rows_on_disk(out / "episodes.csv") >= 2, first, what="the first run wrote episodes")
        overrides = (out / ".hydra" / "overrides.yaml").read_text()
        # a distinguishable (harmless) override: if the second run wrote .hydra/, it would show
        second = subprocess.run(
            EVAL + LONG + ["eval.seed=0", f"hydra.run.dir={out}"],
            cwd=tmp_path,
            capture_output=True,
            text=True,
            timeout=120,
            check=False,
        )
        assert first.poll() is None, "the first run ended before the second started; make it longer"
        assert second.returncode != 0
        message = (second.stderr + second.stdout).strip().splitlines()[-1]
        assert str(out) in message and f"pid {first.pid}" in message and "in use" in message, message
        assert (out / ".hydra" / "overrides.yaml").read_text() == overrides
    finally:
        os.killpg(first.pid, signal.SIGKILL)
        first.wait()
    f = EpisodesFile(out / "episodes.csv")
    assert f.duplicates == 0 and len(f.rows) == rows_on_disk(out / "episodes.csv")


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="finds the workers through /proc")
@pytest.mark.skipif(available_cpus() < 2, reason="eval.workers is capped at the CPUs: one CPU runs in-process")
def test_workers_die_with_a_killed_parent(tmp_path):
    """Defect: kill -9 of the eval left its workers blocked on the task queue for ever (~390 MB each)."""
    out = tmp_path / "run"
    proc = subprocess.Popen(
        EVAL + LONG + ["eval.workers=2", f"hydra.run.dir={out}"],
        cwd=tmp_path,
        start_new_session=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    workers: list[int] = []
    try:
        wait_for(lambda: rows_on_disk(out / "episodes.csv") >= 4, proc, what="the workers finished episodes")
        workers = [pid for pid in children(proc.pid) if is_pool_worker(pid)]
        assert len(workers) == 2, workers
        os.kill(proc.pid, signal.SIGKILL)  # the parent only: its process group lives on
        proc.wait()
        deadline = time.time() + 10
        while any(alive(w) for w in workers) and time.time() < deadline:
            time.sleep(0.1)
        assert not [w for w in workers if alive(w)], "workers outlived their parent"
    finally:
        for pid in workers:  # the defect's orphans, should the test fail
            if alive(pid):
                os.kill(pid, signal.SIGKILL)


def _under_a_file(tmp_path: Path) -> Path:
    (tmp_path / "a_file").write_text("")
    return tmp_path / "a_file" / "run"


def _read_only(tmp_path: Path) -> Path:
    if os.geteuid() == 0:
        pytest.skip("root writes into a 0555 directory; the path-under-a-file case covers root")
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    return ro / "run"


@pytest.mark.parametrize("make", [_under_a_file, _read_only], ids=["under_a_file", "read_only_dir"])
def test_unwritable_output_dir_is_one_line_naming_it(tmp_path, make):
    """Defect: a read-only output directory ended in Hydra's "Unable to configure handler 'file'"."""
    out = make(tmp_path)
    try:
        res = subprocess.run(
            EVAL + ["eval.episodes=1", "planner.budget=[10]", f"hydra.run.dir={out}"],
            cwd=tmp_path,
            capture_output=True,
            text=True,
            timeout=120,
            check=False,
        )
    finally:
        out.parent.chmod(0o755)
    assert res.returncode != 0
    lines = (res.stderr + res.stdout).strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("config error: hydra.run.dir:"), lines
    assert str(out.parent) in lines[0]
