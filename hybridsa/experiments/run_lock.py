"""One writer per run directory: an exclusive lock held for the whole eval run, and a writability check.

Two evals into the same ``hydra.run.dir`` would each run every missing episode and append it, so every
episode would be written twice.  :func:`lock_run_dir` takes an ``fcntl.flock`` on ``eval.lock`` in the
directory; the kernel drops it when the holder exits, even by ``kill -9``, so a crashed run never
leaves a stale lock behind (which a PID file would).  The holder writes its PID into the file, so a
refused second run can say who holds the directory.

The lock file is never deleted: unlinking it while another process waits on it would let a third
process lock a new file of the same name, and two writers would hold "the" lock.
"""

from __future__ import annotations

import contextlib
import fcntl
import os
from collections.abc import Iterator
from pathlib import Path

LOCK_NAME = "eval.lock"


class RunDirInUse(RuntimeError):
    """Another process holds the run directory's lock; the message names the directory and its PID."""


def _holder(lock_path: Path) -> str:
    """``pid N`` of the lock's holder as it wrote it, or a note that it has not (yet) written one."""
    try:
        text = lock_path.read_text().strip()
    except OSError:
        text = ""
    return f"pid {text}" if text.isdigit() else "pid not recorded"


def _busy_message(out: Path, lock_path: Path) -> str:
    return (
        f"{out} is in use by another eval run ({_holder(lock_path)} holds {lock_path}); two runs in one "
        "directory would write every episode twice. Wait for it to finish, or use another hydra.run.dir"
    )


@contextlib.contextmanager
def lock_run_dir(out: str | os.PathLike) -> Iterator[Path]:
    """Hold the exclusive lock of run directory ``out`` (created if missing) for the ``with`` block.

    Raises:
        RunDirInUse: another process holds it; raised before anything but the lock file is written.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    lock_path = out / LOCK_NAME
    # "a": create without truncating, so the holder's PID stays readable until we own the lock
    with open(lock_path, "a+") as f:
        try:
            fcntl.flock(f.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise RunDirInUse(_busy_message(out, lock_path)) from None
        try:
            f.seek(0)
            f.truncate()
            f.write(f"{os.getpid()}\n")
            f.flush()
            yield lock_path
        finally:
            fcntl.flock(f.fileno(), fcntl.LOCK_UN)


def check_not_locked(out: str | os.PathLike) -> None:
    """Refuse a run directory whose lock another process holds, without taking it.

    The entry point calls this before Hydra writes its own files (``.hydra/``, the job log) into the
    directory, so a refused second run leaves the first one's files as they were; :func:`lock_run_dir`
    then takes the lock for real (a run that starts in between is still refused there).

    Raises:
        RunDirInUse: the lock is held.
    """
    lock_path = Path(out) / LOCK_NAME
    with contextlib.ExitStack() as stack:
        try:
            f = stack.enter_context(open(lock_path))
        except OSError:  # no lock file: no run has used the directory (or it cannot be read: mkdir will say)
            return
        try:
            fcntl.flock(f.fileno(), fcntl.LOCK_SH | fcntl.LOCK_NB)
        except BlockingIOError:
            raise RunDirInUse(_busy_message(Path(out), lock_path)) from None
        fcntl.flock(f.fileno(), fcntl.LOCK_UN)


def unwritable_reason(out: str | os.PathLike) -> str | None:
    """Why results cannot be written into directory ``out`` (created if missing), or None if they can.

    Checked on the directory itself if it exists, else on its nearest existing ancestor (mkdir -p
    creates the rest there).
    """
    path = Path(out).absolute()
    if path.exists():
        if not path.is_dir():
            return f"{path} is not a directory"
        target = path
    else:
        target = path.parent
        while not target.exists():
            target = target.parent
        if not target.is_dir():
            return f"{path} cannot be created: {target} is not a directory"
    if not os.access(target, os.W_OK | os.X_OK):
        return f"{target} is not writable" + ("" if target == path else f" (so {path} cannot be created)")
    return None
