"""Where self-play jobs run: a local process pool, or submitit (the same code locally and on a SLURM cluster).

A job is a pure function of its arguments and its seeds (hybridsa/learn/selfplay.py), so the rows do not depend on
where it ran or how many workers ran the jobs.  Two engines, chosen by ``trainer.executor``:

* ``processes``: a spawn-context :class:`concurrent.futures.ProcessPoolExecutor` of ``trainer.workers`` processes,
  one torch thread each (the default);
* ``submitit``: :class:`submitit.AutoExecutor` with ``trainer.submitit`` (``cluster: local`` runs each job in a local
  subprocess, ``slurm`` submits it as a SLURM array task, ``debug`` runs it in this process); the job's pickled
  arguments and its logs live in ``trainer.submitit.folder``.  Why submitit: its executor submits the same pickled
  function to a laptop's subprocesses and to a cluster, so what a cluster runs is what was tested here.
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing as mp
from collections.abc import Callable
from pathlib import Path
from typing import Self

from hybridsa.runs.seeds import init_worker

EXECUTORS = ("processes", "submitit")
#: trainer.submitit keys handed to ``AutoExecutor.update_parameters`` (the rest: cluster, folder)
_SUBMITIT_PARAMETERS = ("timeout_min", "slurm_partition", "cpus_per_task", "mem_gb", "slurm_array_parallelism")


class JobRunner:
    """Runs batches of jobs by ``executor``, keeping a local pool alive between batches.

    Why alive: a spawn worker imports torch and loads the compiled kernel first, 4.6 s for a pool of two on the
    shared 2-core machine when quiet and 10-14 s under load (benchmarks/results/selfplay_speedup.txt), which a pool
    made per self-play batch would pay at every iteration.  Close it (or use it as a context manager) when done.

    Args:
        workers: processes of the ``processes`` pool (0: in this process); ignored by submitit, whose parallelism
            is its cluster's (``slurm_array_parallelism``).
        executor: ``processes`` or ``submitit``.
        submitit: ``{cluster, folder, timeout_min, slurm_partition, cpus_per_task, mem_gb, slurm_array_parallelism}``
            (None values dropped); ``folder`` is required.

    Raises:
        ValueError: an unknown executor, or submitit without a folder.
    """

    def __init__(self, workers: int, executor: str = "processes", submitit: dict | None = None):
        if executor not in EXECUTORS:
            raise ValueError(f"trainer.executor must be one of {EXECUTORS}, got {executor!r}")
        if executor == "submitit" and not (submitit or {}).get("folder"):
            raise ValueError(
                "trainer.executor=submitit needs trainer.submitit.folder (where submitit keeps jobs and logs)"
            )
        self.workers, self.executor, self.submitit = int(workers), executor, dict(submitit or {})
        self._pool: cf.ProcessPoolExecutor | None = None

    def map(self, fn: Callable, jobs: list) -> list:
        """``[fn(job) for job in jobs]``, in job order; ``fn`` is a module-level function (it is pickled)."""
        if self.executor == "submitit":
            return _submitit(fn, jobs, self.submitit)
        if self.workers <= 0 or len(jobs) <= 1:
            return [fn(j) for j in jobs]
        if self._pool is None:
            ctx = mp.get_context("spawn")
            self._pool = cf.ProcessPoolExecutor(max_workers=self.workers, mp_context=ctx, initializer=init_worker)
        return list(self._pool.map(fn, jobs))

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def run_all(fn: Callable, jobs: list, workers: int, executor: str = "processes", submitit: dict | None = None) -> list:
    """One batch through a fresh :class:`JobRunner` (its pool closed after): ``[fn(job) for job in jobs]``."""
    with JobRunner(workers, executor, submitit) as runner:
        return runner.map(fn, jobs)


def _submitit(fn: Callable, jobs: list, cfg: dict) -> list:
    import submitit

    ex = submitit.AutoExecutor(folder=str(Path(cfg["folder"])), cluster=cfg.get("cluster"))
    ex.update_parameters(**{k: cfg[k] for k in _SUBMITIT_PARAMETERS if cfg.get(k) is not None})
    return [job.result() for job in ex.map_array(fn, jobs)]
