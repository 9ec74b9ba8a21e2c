"""Runs in one run directory, resume checks, full disks, byte-identical checkpoints, train config errors.

Each test guards one defect of the reliability issue (the test's docstring says which).  Training is
tiny: TINY of test_train_guided plus FAST below (a 1-3 iteration run on tiger_h8 takes seconds).
"""

from __future__ import annotations

import errno
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch

from hybridsa.domains.tiger import make_tiger_problem
from hybridsa.learn import checkpoint as ckpt
from hybridsa.learn.checkpoint import (
    CheckpointError,
    iteration_path,
    latest_valid,
    load_checkpoint,
    prune,
    save_checkpoint,
)
from hybridsa.learn.config import validate_train_config
from hybridsa.learn.data import buffer_state, make_buffer, targets
from hybridsa.learn.guide import load_guide
from hybridsa.learn.trainer import train
from hybridsa.runs.validate import ConfigError
from tests.learn.test_train_guided import TINY, compose_train

REPO = Path(__file__).resolve().parents[2]
FAST = ["trainer.updates_per_iteration=20", "trainer.eval_episodes=0", "trainer.histograms=false"]
RUN_FILES = ("checkpoint.pt", "checkpoints", "metrics.jsonl", "tb")


def cfg(*overrides):
    return compose_train(FAST + list(overrides))


def snapshot(folder: Path) -> dict:
    """Every file under ``folder`` -> its bytes (what "nothing was written" compares)."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def run2(tmp_path_factory):
    """A finished 2-iteration tiny run (run-0001); tests copy it before changing anything."""
    out = tmp_path_factory.mktemp("run2")
    m = train(cfg("trainer.iterations=2"), out)
    assert m["run_id"] == "run-0001" and m["iteration"] == 2
    return out


@pytest.fixture
def run2_copy(run2, tmp_path):
    dst = tmp_path / "run"
    shutil.copytree(run2, dst)
    return dst


# ----- 1. runs sharing a directory -----


def _payload(run_id: str, iteration: int) -> dict:
    return {"meta": {"run_id": run_id}, "iteration": iteration}


def test_prune_and_latest_valid_only_see_their_own_run(tmp_path):
    """prune() deleted the oldest iter_*.pt whichever run wrote them, latest_valid() returned them too."""
    for it in (5, 6):  # an older, longer run's files (the layout of the code before run ids)
        save_checkpoint(iteration_path(tmp_path, it), _payload("run-0001", it))
    for it in (1, 2, 3):
        save_checkpoint(iteration_path(tmp_path, it), _payload("run-0002", it))
    assert [p.name for p in prune(tmp_path, 2, "run-0002")] == ["iter_0001.pt"]
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "iter_0002.pt",
        "iter_0003.pt",
        "iter_0005.pt",
        "iter_0006.pt",
    ]
    path, payload = latest_valid(tmp_path, "run-0002")
    assert path.name == "iter_0003.pt" and payload["iteration"] == 3
    assert latest_valid(tmp_path, "run-0001")[1]["iteration"] == 6
    assert latest_valid(tmp_path, "run-0009") is None
    assert ckpt.run_id_of({"meta": {}}) == ckpt.LEGACY_RUN  # files from before run ids: one run of their own


def test_fresh_run_archives_older_run_and_resume_continues_the_new_one(run2_copy):
    """A fresh run into a directory holding a longer run deleted its own checkpoints (pruning kept the
    old run's higher numbers) and trainer.resume=true then resumed the old run."""
    out = run2_copy
    before = snapshot(out)
    m = train(cfg("trainer.iterations=1", "trainer.seed=5"), out)
    assert m["run_id"] == "run-0002"
    # The old run moved whole to archive/run-0001, byte for byte; the top level holds the new run only.
    archived = out / "archive" / "run-0001"
    assert snapshot(archived) == {k: v for k, v in before.items() if k.split("/")[0] in RUN_FILES}
    assert [p.name for p in (out / "checkpoints").iterdir()] == ["iter_0001.pt"]
    assert load_checkpoint(out / "checkpoint.pt")["meta"]["run_id"] == "run-0002"
    assert len((out / "metrics.jsonl").read_text().splitlines()) == 1  # no line of the old run mixed in
    m = train(cfg("trainer.iterations=2", "trainer.seed=5", "trainer.resume=true"), out)
    assert (m["run_id"], m["iteration"]) == ("run-0002", 2)
    ck = load_checkpoint(out / "checkpoint.pt")
    assert ck["meta"]["run_id"] == "run-0002" and ck["config"]["trainer"]["seed"] == 5
    assert sorted(p.name for p in (out / "checkpoints").iterdir()) == ["iter_0001.pt", "iter_0002.pt"]
    assert snapshot(archived) == {k: v for k, v in before.items() if k.split("/")[0] in RUN_FILES}
    # A third fresh run takes the next id after every run of the directory, archived ones included.
    from hybridsa.learn.train_dir import current_run_id, next_run_id

    assert next_run_id(out, current_run_id(out)) == "run-0003"


# ----- 2. resuming with other hyperparameters -----


def test_resume_with_other_hyperparameters_is_refused_unless_forced(run2_copy):
    """A resume with another lr (or any other key) went ahead silently with a mix of both configs."""
    out = run2_copy
    before = snapshot(out)
    with pytest.raises(
        ConfigError,
        match=r"trainer\.resume: run run-0001 .*trainer\.lr: 0\.003 -> 0\.01.*"
        r"trainer\.resume=force",
    ) as err:
        train(cfg("trainer.iterations=3", "trainer.lr=0.01", "trainer.resume=true"), out)
    assert "1 key(s) differ: trainer.lr" in str(err.value)  # trainer.iterations extends a run: no difference
    assert snapshot(out) == before  # refused before anything was written
    with pytest.raises(ConfigError, match="cannot change net.hidden"):  # the saved weights have the old shape
        train(cfg("trainer.iterations=3", "net.hidden=8", "trainer.resume=force"), out)
    m = train(cfg("trainer.iterations=3", "trainer.lr=0.01", "trainer.resume=force"), out)
    assert (m["run_id"], m["iteration"]) == ("run-0001", 3)
    ck = load_checkpoint(out / "checkpoint.pt")
    assert ck["config"]["trainer"]["lr"] == 0.01
    assert [g["lr"] for g in ck["optimizer"]["param_groups"]] == [0.01]  # not the saved groups' old lr


@pytest.mark.parametrize("value", ["yes", "1", "0", "[true]"])
def test_resume_accepts_only_false_true_force(value):
    """trainer.resume was a bool: "force" did not exist; anything else must be a config error naming it."""
    with pytest.raises(ConfigError, match=r"^trainer\.resume: .* is not one of \[False, True, 'force'\]"):
        validate_train_config(cfg(f"trainer.resume={value}"))
    for ok in ("false", "true", "force"):
        validate_train_config(cfg(f"trainer.resume={ok}"))


# ----- 3. resuming with fewer iterations -----


def test_resume_with_fewer_iterations_says_nothing_to_do(run2_copy):
    """Resuming a 2-iteration run with trainer.iterations=1 printed a bogus 'finished iteration 2: {}'."""
    out = run2_copy
    before = snapshot(out)
    args = [
        sys.executable,
        str(REPO / "train/train.py"),
        *TINY,
        *FAST,
        "trainer.iterations=1",
        "trainer.resume=true",
        f"hydra.run.dir={out}",
    ]
    res = subprocess.run(args, check=False, capture_output=True, text=True, timeout=120, cwd=REPO)
    assert res.returncode == 0, res.stderr
    assert "nothing to do: run run-0001" in res.stdout and "already has 2 iterations" in res.stdout
    assert "trainer.iterations=1" in res.stdout and "finished" not in res.stdout
    after = snapshot(out)
    assert {k: v for k, v in after.items() if k.split("/")[0] in RUN_FILES} == {
        k: v for k, v in before.items() if k.split("/")[0] in RUN_FILES
    }  # (Hydra rewrote .hydra/, its log)


# ----- 4. domain parameters -----


def test_tiger_net_is_refused_for_another_accuracy(run2):
    """Tiger recorded no parameters: a net trained at accuracy 0.85 loaded for any accuracy."""
    assert load_checkpoint(run2 / "checkpoint.pt")["meta"]["problem_info"]["accuracy"] == 0.85
    load_guide(run2 / "checkpoint.pt", make_tiger_problem(accuracy=0.85, max_steps=8))  # its own Tiger loads
    with pytest.raises(CheckpointError, match=r"accuracy = 0\.85, but this problem has accuracy = 0\.6"):
        load_guide(run2 / "checkpoint.pt", make_tiger_problem(accuracy=0.6, max_steps=8))
    with pytest.raises(CheckpointError, match=r"discount = 0\.95, but this problem has discount = 0\.9"):
        load_guide(run2 / "checkpoint.pt", make_tiger_problem(discount=0.9, max_steps=8))


def test_domain_factories_record_their_parameters():
    """Tag and RockSample recorded none (or only n) of their factory's scalar parameters."""
    from hybridsa.domains.rocksample import make_rocksample_problem
    from hybridsa.domains.tag import make_tag_problem

    assert make_tag_problem(move_away=0.6, discount=0.9).info == {"robot_start": 0, "move_away": 0.6, "discount": 0.9}
    info = make_rocksample_problem(n=4, k=2, seed=3, half_efficiency=10.0).info
    assert {k: info[k] for k in ("n", "k", "seed", "half_efficiency", "discount")} == {
        "n": 4,
        "k": 2,
        "seed": 3,
        "half_efficiency": 10.0,
        "discount": 0.95,
    }
    assert make_tiger_problem("episodic", 0.7, 0.9).info == {
        "variant": "episodic",
        "accuracy": 0.7,
        "discount": 0.9,
        "listen_cost": 1.0,
        "tiger_penalty": 100.0,
        "treasure": 10.0,
    }


# ----- 5. full disk -----


class _FullDisk:
    """A file whose write stores half the bytes and then fails as a full disk does."""

    def __init__(self, f):
        self.f = f

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.f.close()

    def write(self, data):
        self.f.write(data[: len(data) // 2])
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    def __getattr__(self, name):
        return getattr(self.f, name)


def _enospc(*args, **kwargs):
    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


@pytest.mark.parametrize("where", ["write", "fsync", "replace"])
def test_full_disk_leaves_no_temp_file_and_the_old_checkpoint(tmp_path, monkeypatch, where):
    """On a full disk save_checkpoint left its .tmp-PID file behind (and raised a bare OSError)."""
    target = tmp_path / "checkpoint.pt"
    save_checkpoint(target, {"iteration": 1})
    old = target.read_bytes()
    if where == "write":
        monkeypatch.setattr(ckpt, "open", lambda *a, **k: _FullDisk(open(*a, **k)), raising=False)  # noqa: SIM115
    else:
        monkeypatch.setattr(ckpt.os, where, _enospc)
    with pytest.raises(CheckpointError, match=r"could not write checkpoint .*checkpoint\.pt.*No space left"):
        save_checkpoint(target, {"iteration": 2})
    monkeypatch.undo()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["checkpoint.pt"]  # no .checkpoint.pt.tmp-PID
    assert target.read_bytes() == old and load_checkpoint(target)["iteration"] == 1


# ----- 6. byte-identical checkpoints -----


def test_buffer_state_zeroes_the_unfilled_rows():
    """The replay storage preallocates with torch.empty_like: rows past its length were stray memory."""
    buf = make_buffer(16, 4)
    buf.extend(targets(np.ones((3, 5)), [1.0, 2.0, 3.0], np.full((3, 2), 0.5), np.ones((3, 2), bool)))
    raw = buf.state_dict()["_storage"]["_storage"]
    raw["features"][3:] = float("nan")  # what uninitialised memory may hold
    raw["value"][3:] = 7.0
    state = buffer_state(buf)["_storage"]["_storage"]
    assert torch.all(state["features"][3:] == 0) and torch.all(state["value"][3:] == 0)
    assert torch.all(state["features"][:3] == 1) and state["value"][:3].tolist() == [1.0, 2.0, 3.0]
    assert len(buf) == 3 and torch.all(buf.sample()["features"] == 1)  # the rows in use are untouched


def test_identical_runs_write_identical_bytes(run2, tmp_path):
    """Two identical runs wrote checkpoints with different bytes (the buffer's unfilled rows)."""
    train(cfg("trainer.iterations=2"), tmp_path)
    ck = load_checkpoint(tmp_path / "checkpoint.pt")
    assert ck["buffer"]["_storage"]["_len"] < 2000  # there are unfilled rows, so the test can fail
    for name in ("checkpoint.pt", "checkpoints/iter_0001.pt", "checkpoints/iter_0002.pt"):
        assert (tmp_path / name).read_bytes() == (run2 / name).read_bytes(), name


# ----- 7. train config errors -----


@pytest.mark.parametrize(
    "override,key",
    [
        ("trainer.targets=bogus", "trainer.targets"),
        ("trainer.value_target=best", "trainer.value_target"),
        ("net.activation=gelu", "net.activation"),
    ],
)
def test_bad_trainer_enum_is_a_config_error_before_anything_is_written(run2_copy, override, key):
    """trainer.targets=bogus raised a ValueError from inside the trainer instead of a config error."""
    before = snapshot(run2_copy)
    with pytest.raises(ConfigError, match=rf"^{key}: .* is not one of"):
        train(cfg(override), run2_copy)  # a fresh run: it would archive run-0001 were the config accepted
    assert snapshot(run2_copy) == before


def test_train_cli_prints_one_config_error_line(tmp_path):
    """Through train/train.py the bogus value gave a traceback; now one line, as eval/evaluate.py does."""
    out = tmp_path / "run"
    res = subprocess.run(
        [sys.executable, str(REPO / "train/train.py"), *TINY, "trainer.targets=bogus", f"hydra.run.dir={out}"],
        check=False,
        capture_output=True,
        text=True,
        timeout=120,
        cwd=REPO,
    )
    lines = [ln for ln in (res.stdout + res.stderr).splitlines() if ln.strip()]
    assert res.returncode == 1
    assert lines == ["config error: trainer.targets: 'bogus' is not one of ['exact', 'selfplay', 'auto']"]
    assert not any((out / name).exists() for name in RUN_FILES)  # only Hydra's .hydra/ and log
