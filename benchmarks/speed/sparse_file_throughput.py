"""A TagAvoid-sized random sparse ``.pomdp`` file: compiled against Python search, simulations per second.

    PYTHONPATH=. python benchmarks/speed/sparse_file_throughput.py [--reps 5] [--cold] [--append]

(the committed file: ``--reps 7 --cold``, then ``--reps 7 --append`` for the first call from numba's cache)

A seeded random POMDP of TagAvoid's size (870 states, 5 actions, 30 observations; 3 successors per (state,
action) and 3 observations per (action, end state), unequal probabilities) is written to a temporary ``.pomdp``
file and read back with ``hybridsa.read_pomdp``, which stores it sparsely (SparsePOMDP, CSR).  Both engines then
plan from the file's uniform start (a SparseCategoricalBelief) in one process, repetitions alternating (compiled,
Python, compiled, ...), each from a fresh tree: depth 30, c = 10, sequential random rollouts; compiled 20,000
simulations, Python 1,000.  Printed: the read and lowering times, the first compiled call (numba compiles the
kernel, or loads it from its on-disk cache; ``--cold`` points ``NUMBA_CACHE_DIR`` at an empty folder first, so it
compiles), the per-repetition rates and the ratio of the medians (target >= 10x).  The Python engine's first
repetition is the slowest: SparsePOMDP builds each (state, action) row's outcome list the first time a step reaches
it, and the model (with its rows) is shared by the repetitions.

Writes benchmarks/results/sparse_file_throughput.txt (with the commit, the load average and the date).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from hybridsa.experiments.repo import REPO_ROOT, code_version

ROOT = REPO_ROOT
X, A, Z = 870, 5, 30  # TagAvoid's sizes
SUCCESSORS, OBSERVATIONS = 3, 3
SETTINGS = {"max_depth": 30, "exploration": 10.0}
COMPILED_SIMS, PYTHON_SIMS = 20_000, 1_000


def random_file_model(seed: int = 0):
    """A seeded SparsePOMDP of X states, A actions, Z observations, few entries per row."""
    from hybridsa.models.sparse_pomdp import SparsePOMDP

    rng = np.random.default_rng(seed)

    def table(rows: int, cols: int, k: int) -> sp.csr_matrix:
        # k distinct columns per row (argpartition of uniforms: no Python loop), Dirichlet weights
        idx = np.argpartition(rng.random((rows, cols)), k, axis=1)[:, :k]
        p = rng.dirichlet(np.ones(k), size=rows)
        return sp.csr_matrix((p.ravel(), idx.ravel(), np.arange(0, rows * k + 1, k)), shape=(rows, cols))

    T, O = table(X * A, X, SUCCESSORS), table(A * X, Z, OBSERVATIONS)
    R = np.round(rng.normal(size=(X, A)) * 5.0, 3)
    return SparsePOMDP(T, R, O, discount=0.95)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=5, help="alternating repetitions of each engine")
    ap.add_argument("--cold", action="store_true", help="compile into an empty NUMBA_CACHE_DIR (a cold first call)")
    ap.add_argument("--out", default=str(ROOT / "benchmarks" / "results" / "sparse_file_throughput.txt"))
    ap.add_argument("--append", action="store_true", help="append to --out (a cold and a warm run in one file)")
    args = ap.parse_args(argv)
    cache = tempfile.mkdtemp(prefix="numba_cache_") if args.cold else None
    if cache is not None:
        os.environ["NUMBA_CACHE_DIR"] = cache  # read when numba compiles the kernel, i.e. at the first plan below

    from hybridsa.io import read_pomdp, write_pomdp
    from hybridsa.planners.search.compiled import CompiledMCTS
    from hybridsa.planners.search.evaluators import RandomRollout
    from hybridsa.planners.search.mcts import MCTS, MCTSSettings

    flags = (" --cold" if args.cold else "") + (" --append" if args.append else "")
    lines = [f"# python benchmarks/speed/sparse_file_throughput.py --reps {args.reps}{flags}"]
    load = os.getloadavg()
    now = datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")
    lines.append(f"# commit {code_version()}, {now}, load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")

    def say(text: str) -> None:
        print(text, flush=True)
        lines.append(text)

    with tempfile.TemporaryDirectory() as tmp:
        path = write_pomdp(Path(tmp) / "random_tagavoid.pomdp", random_file_model(0))
        t = time.perf_counter()
        pf = read_pomdp(path)
        read_s = time.perf_counter() - t
    m, prior = pf.model, pf.prior()
    t = time.perf_counter()
    low = m.lower()
    lower_s = time.perf_counter() - t
    say(
        f"file: {X} states, {A} actions, {Z} observations; {m.T.nnz} T and {m.O.nnz} O entries; "
        f"{type(m).__name__}, {type(prior).__name__}"
    )
    say(
        f"read {read_s:.3f} s; lower {lower_s * 1e3:.1f} ms ({len(low.out_s2)} outcomes in {len(low.row_start) - 1} rows)"
    )

    def planner(engine, seed):
        return engine(m, MCTSSettings(seed=seed, **SETTINGS), evaluator=RandomRollout(batched=False))

    t = time.perf_counter()
    first = planner(CompiledMCTS, 0).plan(0, prior, 10)
    first_s = time.perf_counter() - t
    assert first.info["engine"] == "compiled"
    kind = "cold compile (empty NUMBA_CACHE_DIR)" if cache else "compile or load from numba's on-disk cache"
    say(f"first compiled call (10 simulations): {first_s:.2f} s, {kind}")

    co, py = [], []
    for rep in range(args.reps):
        p = planner(CompiledMCTS, 1 + rep)
        t = time.perf_counter()
        p.plan(0, prior, COMPILED_SIMS)
        co.append(COMPILED_SIMS / (time.perf_counter() - t))
        p = planner(MCTS, 1 + rep)
        t = time.perf_counter()
        p.plan(0, prior, PYTHON_SIMS)
        py.append(PYTHON_SIMS / (time.perf_counter() - t))
        say(f"rep {rep}: compiled {co[-1]:10.0f} sims/s   python {py[-1]:8.0f} sims/s   ratio {co[-1] / py[-1]:6.1f}x")
    ratio = float(np.median(co) / np.median(py))
    say(
        f"median: compiled {np.median(co):.0f} sims/s, python {np.median(py):.0f} sims/s, "
        f"ratio {ratio:.1f}x (target >= 10x: {'met' if ratio >= 10 else 'NOT met'})"
    )
    end = os.getloadavg()
    say(f"load average at the end {end[0]:.2f} {end[1]:.2f} {end[2]:.2f} ({os.cpu_count()} CPUs)")
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    with open(out, "a" if args.append else "w") as f:
        f.write(("\n" if args.append and out.exists() and out.stat().st_size else "") + "\n".join(lines) + "\n")
    print(f"written to {out}", file=sys.stderr)


if __name__ == "__main__":
    main()
