"""Atomic, checksummed checkpoints, and resume that falls back past a damaged one.

A checkpoint file is ``MAGIC + sha256(payload) hex + "\\n" + payload`` where the payload is a
``torch.save`` of a dict.  Writing goes to a temporary file in the same folder, is fsynced and
then ``os.replace``d over the target, so a kill at any point leaves either the old file or the
new one, never half of one; a file damaged anyway (a full disk, a copy cut short) fails the
checksum and is refused with the path and the reason.  A write that fails (a full disk) removes
its temporary file and raises :class:`CheckpointError`; the previous checkpoint stays as it was.

Runs: every training run has a run id (``run-0001``, ...) recorded in its checkpoints' ``meta``
(:func:`run_id_of`); :func:`prune` and :func:`latest_valid` take the id, so one run never deletes
or resumes from another run's files.  Files written before run ids existed count as one run,
:data:`LEGACY_RUN`.
"""

from __future__ import annotations

import hashlib
import io
import os
import re
import warnings
from pathlib import Path

import torch

MAGIC = b"HYBRIDSA-CKPT-1\n"
_ITER = re.compile(r"^iter_(\d+)\.pt$")
LEGACY_RUN = "run-0000"  # the run id of checkpoints written before runs had ids


class CheckpointError(RuntimeError):
    """A checkpoint that is missing, truncated, corrupt or incompatible (the message says which)."""


def save_checkpoint(path: str | os.PathLike, payload: dict) -> Path:
    """Write ``payload`` to ``path`` atomically with its checksum; returns the path.

    Raises:
        CheckpointError: the write failed (e.g. ``ENOSPC``, a full disk), naming the path and the
            reason; the temporary file is removed and a previous file at ``path`` is untouched.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    buf = io.BytesIO()
    torch.save(payload, buf)
    data = buf.getvalue()
    digest = hashlib.sha256(data).hexdigest().encode()
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    try:
        with open(tmp, "wb") as f:
            f.write(MAGIC + digest + b"\n" + data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException as err:
        # Whatever failed (a full disk, a kill signal turned into an exception), leave no half-written
        # temporary file behind; the target was never touched, since only os.replace writes it.
        tmp.unlink(missing_ok=True)
        if isinstance(err, OSError):
            raise CheckpointError(
                f"could not write checkpoint {str(path)!r}: {err.strerror or err} "
                f"(errno {err.errno}); the previous file there, if any, is intact"
            ) from err
        raise
    return path


def load_checkpoint(path: str | os.PathLike) -> dict:
    """Read and verify a checkpoint.

    Raises:
        CheckpointError: naming the path if it is missing, not a checkpoint, truncated or corrupt.
    """
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"checkpoint {str(path)!r} does not exist (train one with python train/train.py)")
    raw = path.read_bytes()
    head = len(MAGIC) + 65
    if not raw.startswith(MAGIC) or len(raw) < head or raw[head - 1 : head] != b"\n":
        raise CheckpointError(
            f"checkpoint {str(path)!r} is not a hybridsa checkpoint or is truncated in its header ({len(raw)} bytes)"
        )
    digest, data = raw[len(MAGIC) : head - 1].decode("ascii", "replace"), raw[head:]
    if hashlib.sha256(data).hexdigest() != digest:
        raise CheckpointError(
            f"checkpoint {str(path)!r} is corrupt or truncated: the sha256 of its "
            f"{len(data)}-byte payload does not match the recorded one"
        )
    # Our own verified file: it holds numpy/random RNG states, which weights_only refuses.
    return torch.load(io.BytesIO(data), map_location="cpu", weights_only=False)


def iteration_path(folder: str | os.PathLike, iteration: int) -> Path:
    return Path(folder) / f"iter_{iteration:04d}.pt"


def list_iterations(folder: str | os.PathLike) -> list[Path]:
    """The ``iter_NNNN.pt`` files of ``folder``, newest first."""
    folder = Path(folder)
    if not folder.is_dir():
        return []
    found = [(int(m.group(1)), p) for p in folder.iterdir() if (m := _ITER.match(p.name))]
    return [p for _, p in sorted(found, reverse=True)]


def run_id_of(payload: dict) -> str:
    """The run id a checkpoint payload records (:data:`LEGACY_RUN` for files from before run ids)."""
    meta = payload.get("meta") if isinstance(payload, dict) else None
    return str((meta or {}).get("run_id", LEGACY_RUN))


def latest_valid(folder: str | os.PathLike, run_id: str | None = None) -> tuple[Path, dict] | None:
    """The newest checkpoint of ``folder`` that verifies (and, given ``run_id``, belongs to that run).

    Damaged newer files are skipped with a warning; other runs' files are skipped silently.
    """
    for p in list_iterations(folder):
        try:
            payload = load_checkpoint(p)
        except CheckpointError as err:
            warnings.warn(f"skipping {err}; falling back to an older checkpoint", stacklevel=2)
            continue
        if run_id is None or run_id_of(payload) == run_id:
            return p, payload
    return None


def prune(folder: str | os.PathLike, keep: int, run_id: str | None = None) -> list[Path]:
    """Delete all but the ``keep`` newest iteration checkpoints of run ``run_id``; returns the deleted.

    Only files that verify and record ``run_id`` are counted or deleted: another run's files and
    damaged files (whose run cannot be told) are left alone.  ``run_id=None`` counts every valid
    file as one run (files of tests and tools that record no ids).  ``keep >= 2`` leaves a fallback.
    """
    mine = []
    for p in list_iterations(folder):
        try:
            payload = load_checkpoint(p)
        except CheckpointError:
            continue
        if run_id is None or run_id_of(payload) == run_id:
            mine.append(p)
    doomed = mine[max(keep, 1) :]
    for p in doomed:
        p.unlink(missing_ok=True)
    return doomed
