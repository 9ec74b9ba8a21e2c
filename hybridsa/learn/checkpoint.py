"""Atomic, checksummed checkpoints, and resume that falls back past a damaged one.

A checkpoint file is ``MAGIC + sha256(payload) hex + "\\n" + payload`` where the payload is a
``torch.save`` of a dict.  Writing goes to a temporary file in the same folder, is fsynced and
then ``os.replace``d over the target, so a kill at any point leaves either the old file or the
new one, never half of one; a file damaged anyway (a full disk, a copy cut short) fails the
checksum and is refused with the path and the reason.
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


class CheckpointError(RuntimeError):
    """A checkpoint that is missing, truncated, corrupt or incompatible (the message says which)."""


def save_checkpoint(path: str | os.PathLike, payload: dict) -> Path:
    """Write ``payload`` to ``path`` atomically with its checksum; returns the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    buf = io.BytesIO()
    torch.save(payload, buf)
    data = buf.getvalue()
    digest = hashlib.sha256(data).hexdigest().encode()
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    with open(tmp, "wb") as f:
        f.write(MAGIC + digest + b"\n" + data)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)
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
    if not raw.startswith(MAGIC) or len(raw) < head or raw[head - 1:head] != b"\n":
        raise CheckpointError(f"checkpoint {str(path)!r} is not a hybridsa checkpoint or is truncated "
                              f"in its header ({len(raw)} bytes)")
    digest, data = raw[len(MAGIC):head - 1].decode("ascii", "replace"), raw[head:]
    if hashlib.sha256(data).hexdigest() != digest:
        raise CheckpointError(f"checkpoint {str(path)!r} is corrupt or truncated: the sha256 of its "
                              f"{len(data)}-byte payload does not match the recorded one")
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


def latest_valid(folder: str | os.PathLike) -> tuple[Path, dict] | None:
    """The newest checkpoint of ``folder`` that verifies; damaged newer ones are skipped with a warning."""
    for p in list_iterations(folder):
        try:
            return p, load_checkpoint(p)
        except CheckpointError as err:
            warnings.warn(f"skipping {err}; falling back to an older checkpoint", stacklevel=2)
    return None


def prune(folder: str | os.PathLike, keep: int) -> None:
    """Delete all but the ``keep`` newest iteration checkpoints (keep >= 2 leaves a fallback)."""
    for p in list_iterations(folder)[max(keep, 1):]:
        p.unlink(missing_ok=True)
