"""Seeds of episodes and worker-process set-up, shared by eval and self-play."""

from __future__ import annotations

import ctypes
import ctypes.util
import hashlib
import json
import os
import signal
import sys
import threading
import time

import numpy as np
from threadpoolctl import threadpool_limits


def eval_episode_seed(base: int, index: int, setting: dict | None = None) -> int:
    """The seed of evaluation episode ``index``: shared by every planner and budget (common random numbers).

    With ``setting`` (the swept values, budgets excluded) each setting gets its own worlds too:
    needed when a sweep is over random instances (maps) whose episodes are pooled afterwards.
    """
    if setting is None:
        return base * 1_000_000 + index
    text = json.dumps(setting, sort_keys=True, separators=(",", ":"))
    digest = hashlib.sha256(f"{base}:{text}:{index}".encode()).digest()
    return int.from_bytes(digest[:6], "little")


def training_episode_seed(seed: int, iteration: int, index: int, stream: int = 0) -> int:
    """A seed for training episode ``index`` of ``iteration`` that no other (iteration, index, stream) shares."""
    return int(np.random.SeedSequence([seed, iteration, index, stream]).generate_state(1)[0])


#: seconds between the workers' checks that their parent is alive (the fallback to PR_SET_PDEATHSIG)
PARENT_POLL_SECONDS = 0.5
_PR_SET_PDEATHSIG = 1  # <linux/prctl.h>


def init_worker(parent_pid: int | None = None) -> None:
    """Set up a worker process: one thread (the workers are the parallelism), and death with its parent.

    A worker of a killed parent (``kill -9``, the OOM killer) would otherwise wait on its task queue for
    ever, holding its memory. Two mechanisms, because each has a gap:

    * Linux ``prctl(PR_SET_PDEATHSIG, SIGKILL)``: the kernel kills the worker the moment the parent dies,
      even while a compiled (numba) search holds the GIL for a whole decision;
    * a daemon thread that compares ``os.getppid()`` with ``parent_pid`` every
      :data:`PARENT_POLL_SECONDS` and calls ``os._exit``: covers other systems, and a parent that died
      before this initializer ran (then the check fails at once).

    Args:
        parent_pid: the PID of the process that started the pool (``os.getpid()`` there, as
            ``initargs``); None: this process's parent now.
    """
    os.environ["OMP_NUM_THREADS"] = "1"
    # The variable above is read only when a BLAS or OpenMP library loads, and a spawned worker has loaded
    # numpy's BLAS already (it re-imports the parent's main module): cap the loaded pools too, or each worker
    # runs one BLAS thread per core beside its siblings.
    threadpool_limits(limits=1)
    try:
        import torch

        torch.set_num_threads(1)
    except ImportError:  # pragma: no cover - torch is a dependency, but eval does not need it
        pass
    die_with_parent(os.getppid() if parent_pid is None else parent_pid)


def die_with_parent(parent_pid: int) -> None:
    """Make this process exit when process ``parent_pid`` (its parent) does; see :func:`init_worker`.

    Linux sends the death signal when the parent *thread* that started this process exits: the pools of
    eval and self-play are started (``submit``) from their process's main thread, which lives as long as it.
    """
    if sys.platform.startswith("linux"):
        try:
            libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
            libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
        except (OSError, AttributeError):  # pragma: no cover - no usable libc: the thread below still works
            pass
    if os.getppid() != parent_pid:  # died before the death signal was armed
        os._exit(1)

    def watch() -> None:
        while os.getppid() == parent_pid:
            time.sleep(PARENT_POLL_SECONDS)
        os._exit(1)

    threading.Thread(target=watch, name="parent-watch", daemon=True).start()
