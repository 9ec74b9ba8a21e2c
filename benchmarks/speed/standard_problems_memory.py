"""Load time, memory and MCTS speed on the standard POMDPs: RockSample(7, 8) and Tag.

For each problem it measures
* the generative MOMDP (robot cell observed): build time, MCTS simulations/s;
* the flat standard POMDP (the classic files' form: 12,545 states for RockSample(7, 8)) stored
  sparsely: flatten time, bytes held by its CSR tables against the dense (S, A, S) T it replaces,
  ``.pomdp`` write time and size, read-back time and peak Python memory during the read
  (peak RSS of a fresh process), and MCTS simulations/s with the sparse belief.

Usage: ``python benchmarks/speed/standard_problems_memory.py [--sims 2000] [--out results.json]``.
Numbers depend on the machine; the script prints what it measured and nothing else.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

from hybridsa.beliefs.sparse_categorical import SparseCategoricalBelief
from hybridsa.domains.rocksample import make_rocksample_problem
from hybridsa.domains.tag import make_tag_problem
from hybridsa.io import read_pomdp, write_pomdp
from hybridsa.planners.search.evaluators import RandomRollout
from hybridsa.planners.search.mcts import MCTS


def read_peak_rss(path: str) -> int:
    """Peak resident memory added by reading ``path``, measured in a fresh process (bytes).

    tracemalloc would slow the tokenizer ~20x, so this reads the kernel's high-water mark
    (``VmHWM`` in /proc/self/status: per address space, so unlike ``ru_maxrss`` it does not
    inherit the parent's peak across fork + exec) after the imports and after the read.
    """
    code = (
        "import sys\n"
        "def hwm():\n"
        "    for ln in open('/proc/self/status'):\n"
        "        if ln.startswith('VmHWM:'):\n"
        "            return int(ln.split()[1]) * 1024\n"
        "from hybridsa.io import read_pomdp\n"
        "a = hwm()\n"
        "read_pomdp(sys.argv[1], form='sparse')\n"
        "print(hwm() - a)\n"
    )
    out = subprocess.run([sys.executable, "-c", code, path], capture_output=True, text=True, check=True)
    return int(out.stdout.strip())


def sims_per_second(model, s, belief, sims: int, depth: int, seed: int = 0) -> float:
    """Simulations per second of the Python engine with sequential random rollouts.

    Sequential, not the engine's batched rollouts: those cache batches per (s, x, depth) key, and
    with 10^4 hidden states a key rarely recurs, so numpy overhead dominates (RockSample(7, 8):
    ~360 vs ~5,200 sims/s measured on a loaded 2-core machine).
    """
    planner = MCTS(model, max_depth=depth, exploration=10.0, seed=seed, evaluator=RandomRollout(batched=False))
    planner.plan(s, belief, 50)  # warm the lazily built outcome rows a little
    planner.reset()
    res = planner.plan(s, belief, sims)
    return res.simulations / res.seconds


def measure(problem, flatten, sims: int, depth: int) -> dict:
    out: dict = {"problem": problem.name}
    m, s0 = problem.model, problem.initial_state
    out["generative"] = {
        "observable_states": m.num_states,
        "hidden_states": m.num_hidden,
        "actions": m.num_actions,
        "mcts_sims_per_s": round(sims_per_second(m, s0, problem.prior, sims, depth)),
    }
    t = time.perf_counter()
    flat, index = flatten(m)
    t_flat = time.perf_counter() - t
    X, A = flat.num_hidden, flat.num_actions
    start = np.zeros(X)
    for x in range(m.num_hidden):
        start[index[(s0, x)]] = problem.prior.probs[x]
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, f"{problem.name}.pomdp")
        t = time.perf_counter()
        write_pomdp(path, flat, start)
        t_write = time.perf_counter() - t
        size = os.path.getsize(path)
        t = time.perf_counter()
        pf = read_pomdp(path, form="sparse", terminal_states=[X - 1])
        t_read = time.perf_counter() - t
        peak = read_peak_rss(path)
    back = pf.model
    same = abs(back.T - flat.T).max() == 0 and abs(back.O - flat.O).max() == 0 and np.array_equal(back.R, flat.R)
    belief = SparseCategoricalBelief.from_probs(pf.start, back)
    out["flat"] = {
        "states": X,
        "actions": A,
        "observations": flat.num_observations,
        "T_nonzeros": int(flat.T.nnz),
        "O_nonzeros": int(flat.O.nnz),
        "sparse_bytes": flat.nbytes(),
        "dense_T_bytes": X * A * X * 8,
        "flatten_s": round(t_flat, 3),
        "write_s": round(t_write, 3),
        "file_bytes": size,
        "read_s": round(t_read, 3),
        "read_peak_rss_increase_bytes": int(peak),
        "round_trip_exact": bool(same),
        "mcts_sims_per_s": round(sims_per_second(back, 0, belief, sims, depth)),
    }
    return out


def main(argv=None) -> list[dict]:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sims", type=int, default=2000)
    ap.add_argument("--depth", type=int, default=20)
    ap.add_argument("--out", default=None)
    args = ap.parse_args(argv)
    rows = [
        measure(make_rocksample_problem(7, 8), lambda m: m.to_classic_pomdp(), args.sims, args.depth),
        measure(make_tag_problem(), lambda m: m.to_sparse_pomdp(), args.sims, args.depth),
    ]
    text = json.dumps(rows, indent=2)
    print(text)
    if args.out:
        with open(args.out, "w") as f:
            f.write(text + "\n")
    return rows


if __name__ == "__main__":
    main()
