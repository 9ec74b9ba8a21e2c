"""Self-play's speed-up from parallel workers: one batch of episodes in this process, in a local process pool and
through submitit's local executor (the code path of a SLURM array task), wall time side by side.

The trainer keeps its pool alive for the whole run (hybridsa/learn/executors.py, JobRunner), so the pool's row is
timed warm (its workers started by an untimed batch) and a cold pool's start-up is reported beside it; submitit
starts a process per job at every batch, as a cluster does.

The batch is pure-search self-play (iteration 0 of ``train/train.py``: POMCP, no net) on RockSample(7,8) at
``--budget`` simulations per decision, ``--episodes`` episodes split into ``--workers`` jobs.  The rows are the same
whichever way it runs (tests/learn/test_train_guided.py); only the wall time differs.  Each way runs ``--reps``
times, alternated, and the median wall time is reported with the speed-up over one process.

    python benchmarks/speed/selfplay_speedup.py --episodes 8 --budget 2000 --workers 2 --reps 3 \
        --out benchmarks/results/selfplay_speedup.txt
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from pathlib import Path

from hybridsa.experiments.repo import code_version
from hybridsa.experiments.results import atomic_write_text
from hybridsa.learn.executors import JobRunner
from hybridsa.learn.selfplay import run_jobs, split_seeds


def batch(episodes: int, budget: int, parts: int) -> list[dict]:
    """The jobs of one self-play batch: ``episodes`` seeded episodes in ``parts`` jobs."""
    job = {
        "domain_factory": {"_target_": "hybridsa.domains.rocksample.make_rocksample_problem", "n": 7, "k": 8},
        "settings": {"max_depth": 30, "exploration": 20.0, "selection": "ucb1"},
        "budget": budget,
        "payload": None,
        "feature_spec": {},
        "backend": "compiled",
    }
    seeds = [(1000 + i, 2000 + i) for i in range(episodes)]
    return [{**job, "seeds": part} for part in split_seeds(seeds, parts)]


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=8)
    ap.add_argument("--budget", type=int, default=2000)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--out", type=Path)
    args = ap.parse_args(argv)
    lines = [
        (
            f"# python benchmarks/speed/selfplay_speedup.py --episodes {args.episodes} --budget {args.budget} "
            f"--workers {args.workers} --reps {args.reps}"
        ),
        (
            f"# {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, commit {code_version()}, load average "
            f"{' '.join(f'{v:.1f}' for v in os.getloadavg())} ({os.cpu_count()} cores); RockSample(7,8) "
            "pure-search self-play; wall seconds of the batch (median of reps)"
        ),
    ]
    print("\n".join(lines), flush=True)
    with tempfile.TemporaryDirectory() as tmp, JobRunner(args.workers) as pool:
        t0 = time.perf_counter()
        run_jobs(batch(args.workers, 100, args.workers), args.workers, runner=pool)  # start the workers, untimed
        cold = time.perf_counter() - t0
        ways = {
            "one process": lambda: run_jobs(batch(args.episodes, args.budget, 1), 0),
            f"{args.workers} processes (warm pool)": lambda: run_jobs(
                batch(args.episodes, args.budget, args.workers), args.workers, runner=pool
            ),
            f"submitit local, {args.workers} jobs": lambda: run_jobs(
                batch(args.episodes, args.budget, args.workers),
                args.workers,
                executor="submitit",
                submitit={"cluster": "local", "folder": str(Path(tmp) / "submitit"), "timeout_min": 30},
            ),
        }
        run_jobs(batch(1, args.budget, 1), 0)  # untimed: compile / load the kernel in this process
        walls = {name: [] for name in ways}
        returns = {}
        for rep in range(args.reps):
            for name, f in list(ways.items())[:: 1 if rep % 2 else -1]:
                t0 = time.perf_counter()
                out = f()
                walls[name].append(time.perf_counter() - t0)
                returns[name] = [r for job in out for r in job["returns"]]
    line = f"# a cold pool of {args.workers} workers took {cold:.2f} s to start and run a tiny batch"
    print(line, flush=True)
    lines.append(line)
    base = statistics.median(walls["one process"])
    for name, w in walls.items():
        same = "same returns" if returns[name] == returns["one process"] else "RETURNS DIFFER"
        line = f"{name:<28} {statistics.median(w):7.2f} s  speed-up {base / statistics.median(w):.2f}x  ({same})"
        print(line, flush=True)
        lines.append(line)
    lines.append(f"# load average at the end {' '.join(f'{v:.1f}' for v in os.getloadavg())}")
    if args.out is not None:
        atomic_write_text(args.out, "\n".join(lines) + "\n")
        print(f"written to {args.out}")


if __name__ == "__main__":
    main()
