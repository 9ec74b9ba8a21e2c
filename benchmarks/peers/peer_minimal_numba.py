"""Peer benchmark: our compiled POMCP vs a minimal hand-written numba POMCP on Tiger, in one process.

Both plan the continuing ("reset") Tiger with the same depth, discount, UCB1 exploration constant and uniformly
random rollouts, from the uniform belief with a fresh tree per search.  Ours is ``CompiledMCTS``
(hybridsa/planners/search/compiled/), built as benchmarks/peers/peer_pomdp_py.py builds it; the peer is
benchmarks/peers/minimal_pomcp_tiger.py, one problem hard-coded in ~80 lines of ``@njit``.

After a warm-up call of each (10 simulations, timed apart: numba compiling, or loading its cache), the two
alternate rep by rep (the first of each pair alternating too), each search timed with ``time.perf_counter`` around
the call.  Printed: the simulations per second of both in every rep, the median of each, the greedy root action of
both per rep (expected listen), and last ``ratio_sims_per_s=<median over reps of ours / minimal>``.

    python benchmarks/peers/peer_minimal_numba.py                         # 10^5 simulations, 7 reps
    python benchmarks/peers/peer_minimal_numba.py --sims 20000 --reps 2   # quick
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

if str(Path(__file__).resolve().parent) not in sys.path:  # the peers beside this script, also when it is imported
    sys.path.insert(0, str(Path(__file__).resolve().parent))

from minimal_pomcp_tiger import search
from peer_pomdp_py import ACTION_NAMES, header_lines, ours

from hybridsa.domains.tiger import tiger_prior
from hybridsa.experiments.results import atomic_write_text
from hybridsa.planners.search.compiled import CompiledMCTS

UNIFORM = np.array([0.5, 0.5])


def time_ours(sims: int, args, seed: int) -> tuple[float, int]:
    """Seconds of one fresh-tree compiled search of ``sims`` simulations (planner built outside the clock), and its
    greedy action."""
    model, mcts = ours(sims, args.depth, args.gamma, args.c, seed=seed, engine=CompiledMCTS)
    belief = tiger_prior(model)
    t = time.perf_counter()
    res = mcts.plan(0, belief, sims)
    dt = time.perf_counter() - t
    assert res.simulations == sims, (res.simulations, sims)
    return dt, res.action


def time_minimal(sims: int, args, seed: int) -> tuple[float, int]:
    """Seconds of one search of the minimal kernel (its tree is allocated inside), and its greedy action."""
    t = time.perf_counter()
    q, visits = search(UNIFORM, sims, args.depth, float(args.gamma), float(args.c), seed)
    dt = time.perf_counter() - t
    assert int(visits.sum()) == sims, (visits, sims)
    return dt, int(np.argmax(q))


def main(argv=None) -> float:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sims", type=int, default=100_000, help="simulations per timed search")
    ap.add_argument("--reps", type=int, default=7)
    ap.add_argument("--depth", type=int, default=10)
    ap.add_argument("--gamma", type=float, default=0.95)
    ap.add_argument("--c", type=float, default=50.0, help="UCB1 exploration constant (pomdp_py's Tiger example)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, help="also write the output here (atomically), with the machine's load")
    args = ap.parse_args(argv)
    if args.reps < 1 or args.sims < 1:
        ap.error("--reps and --sims must be >= 1")
    lines: list[str] = []

    def emit(line: str = "") -> None:  # stdout, and the --out file
        print(line, flush=True)
        lines.append(line)

    for line in header_lines("benchmarks/peers/peer_minimal_numba.py", argv):
        emit(line)
    emit(
        f"speed: depth={args.depth} gamma={args.gamma} c={args.c} sims/search={args.sims} reps={args.reps} "
        "(uniform belief, fresh tree per search, alternating)"
    )
    first_ours, _ = time_ours(10, args, seed=args.seed)  # the first calls load (or compile) the kernels
    first_min, _ = time_minimal(10, args, seed=args.seed)
    emit(f"  first call (10 sims): hybridsa compiled {first_ours:.2f} s, minimal numba {first_min:.2f} s")
    mine, theirs, ratios, greedy = [], [], [], {"hybridsa": [], "minimal": []}
    for rep in range(args.reps):
        seed = args.seed + rep
        if rep % 2 == 0:
            t_ours, a_ours = time_ours(args.sims, args, seed)
            t_min, a_min = time_minimal(args.sims, args, seed)
        else:
            t_min, a_min = time_minimal(args.sims, args, seed)
            t_ours, a_ours = time_ours(args.sims, args, seed)
        mine.append(args.sims / t_ours)
        theirs.append(args.sims / t_min)
        ratios.append(mine[-1] / theirs[-1])
        greedy["hybridsa"].append(a_ours)
        greedy["minimal"].append(a_min)
        emit(
            f"  rep {rep}: hybridsa compiled {mine[-1]:10.0f} sims/s   minimal numba {theirs[-1]:10.0f} sims/s   "
            f"ratio {ratios[-1]:.2f}   greedy {ACTION_NAMES[a_ours]} / {ACTION_NAMES[a_min]}"
        )
    emit(f"  hybridsa MCTS (compiled): {statistics.median(mine):10.0f} sims/s (median)")
    emit(f"  minimal numba POMCP     : {statistics.median(theirs):10.0f} sims/s (median)")
    emit(  # expected "listen"; with c = 50 against returns of hundreds, UCB1 locks onto an opening on some seeds
        "greedy root action at the uniform belief, reps choosing listen: "
        + ", ".join(f"{k} {sum(a == 0 for a in v)}/{args.reps}" for k, v in greedy.items())
    )
    ratio = statistics.median(ratios)
    emit(f"ratio_sims_per_s={ratio:.2f}")
    emit(f"# load average at the end {' '.join(f'{v:.1f}' for v in os.getloadavg())}")
    if args.out is not None:
        atomic_write_text(args.out, "\n".join(lines) + "\n")
    return ratio


if __name__ == "__main__":
    main()
