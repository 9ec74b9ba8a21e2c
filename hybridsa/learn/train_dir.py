"""The run directory of ``train/train.py``: run ids, archiving an older run, and the resume check.

A run directory (``outputs/train/<domain>`` by default, fixed so that ``trainer.resume=true`` finds
it again) holds one *current* run at its top level: :data:`RUN_FILES` (``checkpoint.pt``,
``checkpoints/iter_NNNN.pt``, ``metrics.jsonl``, ``tb/``).  Every run has a run id
(``run-0001``, ``run-0002``, ...) recorded in its checkpoints' ``meta["run_id"]``.

* A fresh run (``trainer.resume=false``) into a directory that holds a run first moves that run's
  files into ``archive/<its run id>/`` (nothing is deleted, and the two runs' iterations, metrics
  and TensorBoard curves never mix), then takes the next id: one more than the highest id of the
  directory, archived runs included (``run-0001`` in an empty directory, so identical runs into
  two fresh directories write identical checkpoints).
* ``trainer.resume=true`` continues the current run: the run recorded by the newest valid
  ``checkpoints/iter_NNNN.pt`` (after a fresh run's archiving, the files there are one run's),
  with its id.  Its stored config must equal this one except for :data:`RESUME_FREE_KEYS`
  (:func:`check_resume_config`); ``trainer.resume=force`` continues with the new values anyway.

Files of checkpoints written before run ids existed count as the run
:data:`~hybridsa.learn.checkpoint.LEGACY_RUN` (``run-0000``).
"""

from __future__ import annotations

import logging
import os
import re
from pathlib import Path

from hybridsa.learn.checkpoint import CheckpointError, latest_valid, load_checkpoint, run_id_of
from hybridsa.runs.validate import ConfigError

log = logging.getLogger(__name__)

RUN_FILES = ("checkpoint.pt", "checkpoints", "metrics.jsonl", "tb")
ARCHIVE = "archive"
_RUN_ID = re.compile(r"^run-(\d+)$")

# Keys a resumed run may change without trainer.resume=force: they extend the run or change how it
# is run and shown, not what it computes (episodes are seeded one by one, so the worker count does
# not change them; keep_checkpoints only decides how many old files stay on disk).
RESUME_FREE_KEYS = (
    "trainer.iterations",
    "trainer.resume",
    "trainer.progress",
    "trainer.histograms",
    "trainer.workers",
    "trainer.executor",
    "trainer.submitit.",  # a prefix ending in "." covers the group; where jobs run changes no row
    "trainer.keep_checkpoints",
)

# Keys even trainer.resume=force cannot change: the saved weights and the saved replay storage have
# the old shapes (a prefix ending in "." covers a whole group).
FIXED_KEYS = ("net.", "trainer.buffer_capacity")


def run_id(number: int) -> str:
    """``run-0007`` for 7."""
    return f"run-{number:04d}"


def _run_number(rid: str | None) -> int | None:
    m = _RUN_ID.match(rid or "")
    return int(m.group(1)) if m else None


def has_run_files(out: str | os.PathLike) -> bool:
    """Whether ``out`` holds any file of a run at its top level."""
    return any((Path(out) / name).exists() for name in RUN_FILES)


def current_run_id(out: str | os.PathLike) -> str | None:
    """The id of the run at the top of ``out``: from its newest valid iteration checkpoint, else from
    ``checkpoint.pt``; None where neither verifies (no run, or only damaged files)."""
    out = Path(out)
    found = latest_valid(out / "checkpoints")
    if found is not None:
        return run_id_of(found[1])
    try:
        return run_id_of(load_checkpoint(out / "checkpoint.pt"))
    except CheckpointError:
        return None


def next_run_id(out: str | os.PathLike, current: str | None) -> str:
    """One more than the highest run id of ``out``: ``current`` and the archived runs' folder names."""
    numbers = [n for n in [_run_number(current)] if n is not None]
    archive = Path(out) / ARCHIVE
    if archive.is_dir():
        numbers += [n for p in archive.iterdir() if (n := _run_number(p.name)) is not None]
    return run_id(max(numbers, default=0) + 1)


def archive_run(out: str | os.PathLike, rid: str | None) -> Path | None:
    """Move the run files at the top of ``out`` into ``archive/<rid>/``; returns that folder (None: none there).

    Each file or folder is moved by ``os.replace`` within ``out``, so nothing is copied or lost.  A run
    of unknown id (only damaged checkpoints) goes to ``archive/run-unknown``; a folder name already
    taken gets a ``-2``, ``-3``, ... suffix.
    """
    out = Path(out)
    present = [out / name for name in RUN_FILES if (out / name).exists()]
    if not present:
        return None
    base = out / ARCHIVE / (rid or "run-unknown")
    dest, k = base, 1
    while dest.exists():
        k += 1
        dest = base.with_name(f"{base.name}-{k}")
    dest.mkdir(parents=True)
    for p in present:
        os.replace(p, dest / p.name)
    log.warning(
        "a fresh run (trainer.resume=false) into %s: moved the previous run %s to %s "
        "(trainer.resume=true continues the latest run instead)",
        out,
        rid or "(unknown id)",
        dest,
    )
    return dest


def _flatten(d, prefix: str = "") -> dict:
    """Nested dicts -> ``{"a.b.c": value}`` (lists are values)."""
    if not isinstance(d, dict):
        return {prefix[:-1]: d}
    out = {}
    for k, v in d.items():
        out.update(_flatten(v, f"{prefix}{k}.") if isinstance(v, dict) and v else {f"{prefix}{k}": v})
    return out


_ABSENT = "<absent>"


def config_diff(old: dict, new: dict, ignore=RESUME_FREE_KEYS) -> list[tuple[str, object, object]]:
    """``(key, old value, new value)`` for every dotted key whose value differs, ``ignore`` left out
    (a key only one side has shows ``<absent>`` on the other)."""
    a, b = _flatten(old or {}), _flatten(new or {})
    return [
        (k, a.get(k, _ABSENT), b.get(k, _ABSENT))
        for k in sorted(set(a) | set(b))
        if not any(k == f or (f.endswith(".") and k.startswith(f)) for f in ignore)
        and a.get(k, _ABSENT) != b.get(k, _ABSENT)
    ]


def check_resume_config(stored: dict, current: dict, force: bool, rid: str, where: str) -> list[tuple]:
    """Refuse to resume run ``rid`` (from the file ``where``) with other hyperparameters unless ``force``.

    Returns:
        the differences (logged as a warning where ``force`` lets them through).

    Raises:
        ConfigError: naming ``trainer.resume`` and every differing key with its old and new value; with
            ``force`` too where a key of :data:`FIXED_KEYS` differs.
    """
    diffs = config_diff(stored, current)
    if not diffs:
        return diffs
    listed = "; ".join(f"{k}: {a!r} -> {b!r}" for k, a, b in diffs)
    fixed = [k for k, _, _ in diffs if any(k == f or (f.endswith(".") and k.startswith(f)) for f in FIXED_KEYS)]
    if force and fixed:
        raise ConfigError(
            f"trainer.resume=force: run {rid} ({where}) cannot change {', '.join(fixed)} "
            f"(its saved net and replay buffer have the old shapes); differences: {listed}"
        )
    if not force:
        raise ConfigError(
            f"trainer.resume: run {rid} ({where}) was trained with another config, "
            f"{len(diffs)} key(s) differ: {listed}. Pass trainer.resume=force to continue it with "
            f"the new values, or trainer.resume=false for a fresh run (the old one is moved to "
            f"{ARCHIVE}/); only {', '.join(RESUME_FREE_KEYS)} may differ freely"
        )
    log.warning("trainer.resume=force: continuing run %s with a changed config: %s", rid, listed)
    return diffs
