"""Throughput of the compiled kernel with POMCP's knowledge levels, and of plain searches before and after them.

Two comparisons, each alternated rep by rep in one process (two processes on the shared 2-core machine differed by
±30 %, benchmarks/speed/kernel_ab.py):

* ``tiger`` (and ``rocksample_7_8``) plain: the kernel at a baseline commit (``--baseline``, loaded from git under
  another module name beside today's package, as kernel_ab.py does) against today's with ``know=None``: the loop
  alone, the same root samples, a fresh tree, the same random stream; depth 20, c = 1 (throughput.py's search);
* ``rocksample_7_8`` with and without knowledge (hybridsa/domains/rocksample_knowledge.py, the published level:
  preferred in the tree and in rollouts): today's planner from the start state with the exact belief, a fresh tree
  per search, depth 90, c = 20 (conf/planner/pomcp_published.yaml's settings, simulations instead of seconds).

    python benchmarks/speed/knowledge_throughput.py --baseline HEAD --sims 20000 --reps 9
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from hybridsa.experiments.kernel_timing import alternate, baseline_loop

_NO_CAP = np.int64(2**62)


def plain_case(problem, sims: int):
    """``(call(loop, with_know))``: one search of ``sims`` simulations of the loop alone, on a fresh tree."""
    from hybridsa.planners.search.compiled import CompiledMCTS
    from hybridsa.planners.search.compiled.rng import new_state
    from hybridsa.planners.search.mcts import MCTSSettings

    pl = CompiledMCTS(problem.model, MCTSSettings(max_depth=20, exploration=1.0, seed=0), capacity=sims + 2)
    s0 = pl.lowered.state_id(problem.initial_state)
    xs, th = pl.lowered.sample_root(problem.prior, np.random.default_rng(0), sims)
    gamma = float(pl.discount)

    def call(loop, new: bool):
        pl.tree.clear()
        pl.tree.new_root(s0)
        t = pl.tree.plain_arrays()
        head = (pl._m_plain, t, tuple(pl._ev), None, None, None) + ((None,) if new else ())
        return loop(*head, s0, xs, th, sims, 20, gamma, 1.0, False, _NO_CAP, new_state(7))

    return call


def planner_case(problem, knowledge, sims: int):
    """One search of ``sims`` simulations through today's planner (fresh tree), with or without ``knowledge``."""
    from hybridsa.planners.search.compiled import CompiledMCTS
    from hybridsa.planners.search.mcts import MCTSSettings

    pl = CompiledMCTS(problem.model, MCTSSettings(max_depth=90, exploration=20.0, seed=0), knowledge=knowledge)

    def call():
        pl.reset()
        return pl.plan(problem.initial_state, problem.prior, sims).simulations

    return call


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", default="HEAD", help="the commit whose kernel.py is the plain baseline")
    ap.add_argument("--sims", type=int, default=20000)
    ap.add_argument("--reps", type=int, default=9)
    ap.add_argument("--out", type=Path)
    args = ap.parse_args(argv)
    from hybridsa.domains.knowledge import published_knowledge
    from hybridsa.domains.rocksample import make_rocksample_problem
    from hybridsa.domains.tiger import make_tiger_problem
    from hybridsa.planners.search.compiled.kernel import simulate

    lines = [
        (
            f"# python benchmarks/speed/knowledge_throughput.py --baseline {args.baseline} --sims {args.sims} "
            f"--reps {args.reps}"
        ),
        (
            f"# {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, load average {os.getloadavg()[0]:.1f} "
            f"({os.cpu_count()} cores); sims/s: median of reps; ratio: median of per-rep ratios [range]"
        ),
    ]
    print("\n".join(lines), flush=True)
    rs = make_rocksample_problem(7, 8)
    with tempfile.TemporaryDirectory() as tmp:
        old = baseline_loop(args.baseline, Path(tmp))
        for name, problem in (("tiger", make_tiger_problem()), ("rocksample_7_8", rs)):
            call = plain_case(problem, args.sims)
            rates = alternate(
                {"old": lambda f=call: f(old, False), "new": lambda f=call: f(simulate, True)}, args.sims, args.reps
            )
            ratios = [a / b for a, b in zip(rates["new"], rates["old"])]
            line = (
                f"plain {name:<16} {args.baseline} {statistics.median(rates['old']):>10,.0f}  today "
                f"{statistics.median(rates['new']):>10,.0f}  today/{args.baseline} {statistics.median(ratios):.3f} "
                f"[{min(ratios):.3f}, {max(ratios):.3f}]"
            )
            print(line, flush=True)
            lines.append(line)
    calls = {
        "none": planner_case(rs, None, args.sims),
        "preferred": planner_case(rs, published_knowledge(rs.model), args.sims),
    }
    rates = alternate(calls, args.sims, args.reps)
    ratios = [a / b for a, b in zip(rates["preferred"], rates["none"])]
    line = (
        f"rocksample_7_8 depth 90 c 20: no knowledge {statistics.median(rates['none']):>10,.0f}  knowledge "
        f"{statistics.median(rates['preferred']):>10,.0f}  knowledge/none {statistics.median(ratios):.3f} "
        f"[{min(ratios):.3f}, {max(ratios):.3f}]"
    )
    print(line, flush=True)
    lines.append(line)
    if args.out:
        args.out.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    sys.exit(main())
