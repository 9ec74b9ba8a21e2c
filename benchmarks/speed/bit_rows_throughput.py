"""Throughput of the compiled kernel after bit rows (hybridsa/models/lowered.py), alternated in one process.

Three comparisons (hybridsa/experiments/kernel_timing.py: rep by rep, the order reversed every other rep):

* plain loop, a baseline commit's kernel (``--baseline``, before bit rows) against today's, on tiger, uav, grid5,
  seq_3x10, uav_continuous and rocksample_7_8 (its rows per (s, x, a), ``lower_dense``, in both): the loop alone, the same root samples, a
  fresh tree, the same random stream; depth 20, c = 1 (throughput.py's search).  What bit rows cost the models
  that do not use them (numba compiles their layout without the bit-row branch);
* rocksample_7_8 and rocksample_11_11 in today's kernel, the dense rows against the bit rows (``RockSample.lower``
  since bit rows) (the same search, visit for visit:
  tests/planners/test_bit_rows.py);
* rocksample_15_15 at POMCP's published settings (knowledge levels, depth 90, c = 20; conf/planner/pomcp_published.yaml),
  the compiled engine on bit rows against the Python engine (its only engine before): simulations per second.

    python benchmarks/speed/bit_rows_throughput.py --baseline 3dcd9e6 --sims 20000 --reps 9 \
        --out benchmarks/results/bit_rows_throughput.txt
"""

from __future__ import annotations

import argparse
import collections
import os
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from hybridsa.domains.rocksample import RockSample
from hybridsa.experiments.kernel_timing import alternate, baseline_loop
from hybridsa.experiments.repo import code_version, load_problem
from hybridsa.experiments.results import atomic_write_text

_NO_CAP = np.int64(2**62)
PLAIN = ("tiger", "uav", "grid5", "seq_3x10", "uav_continuous", "rocksample_7_8")
#: ModelArrays before bit rows: the same fields without row_base, row_bit, out_x_and
_OLD_FIELDS = 21


class _DenseRows(RockSample):
    """RockSample lowered to rows per (s, x, a), as before bit rows (``RockSample.lower_dense``)."""

    def lower(self):
        return self.lower_dense()


def loop_case(model, problem, sims: int):
    """``call(loop, old)``: one search of ``sims`` simulations of the loop alone on ``model``, on a fresh tree;
    ``old`` hands the loop the ModelArrays of before bit rows."""
    from hybridsa.planners.search.compiled import CompiledMCTS
    from hybridsa.planners.search.compiled.rng import new_state
    from hybridsa.planners.search.mcts import MCTSSettings

    pl = CompiledMCTS(model, MCTSSettings(max_depth=20, exploration=1.0, seed=0), capacity=sims + 2)
    s0 = pl.lowered.state_id(problem.initial_state)
    xs, th = pl.lowered.sample_root(problem.prior, np.random.default_rng(0), sims)
    gamma = float(pl.discount)
    m = pl._m_plain
    OldArrays = collections.namedtuple("ModelArrays", pl._m._fields[:_OLD_FIELDS])
    m_old = OldArrays(*m[:_OLD_FIELDS])

    def call(loop, old: bool):
        pl.tree.clear()
        pl.tree.new_root(s0)
        t = pl.tree.plain_arrays()
        head = (m_old if old else m, t, tuple(pl._ev), None, None, None, None)
        return loop(*head, s0, xs, th, sims, 20, gamma, 1.0, False, _NO_CAP, new_state(7))

    return call


def engine_case(problem, backend: str, sims: int):
    """One search of ``sims`` simulations of POMCP as published on ``backend``, from the start state, fresh tree."""
    from hydra import compose, initialize_config_dir

    from hybridsa.experiments.repo import CONF_DIR
    from hybridsa.runs.build_planner import build_planner

    with initialize_config_dir(version_base="1.3", config_dir=str(CONF_DIR)):
        cfg = compose("eval", overrides=["experiment=standard_published", f"backend={backend}"])
    pl = build_planner(cfg.planner, problem, 0)

    def call():
        pl.reset()
        return pl.plan(problem.initial_state, problem.prior, sims).simulations

    return call


def _ratio_line(label: str, names: tuple[str, str], rates: dict) -> str:
    a, b = names
    ratios = [x / y for x, y in zip(rates[b], rates[a])]
    return (
        f"{label:<34} {a} {statistics.median(rates[a]):>11,.0f}  {b} {statistics.median(rates[b]):>11,.0f}  "
        f"{b}/{a} {statistics.median(ratios):.3f} [{min(ratios):.3f}, {max(ratios):.3f}]"
    )


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", required=True, help="a commit before bit rows (its kernel.py is the baseline)")
    ap.add_argument("--sims", type=int, default=20000)
    ap.add_argument("--python-sims", type=int, default=1000, help="simulations per search on the Python engine")
    ap.add_argument("--reps", type=int, default=9)
    ap.add_argument("--out", type=Path)
    args = ap.parse_args(argv)
    from hybridsa.experiments.config import register_configs
    from hybridsa.planners.search.compiled.kernel import simulate

    register_configs()
    lines = [
        (
            f"# python benchmarks/speed/bit_rows_throughput.py --baseline {args.baseline} --sims {args.sims} "
            f"--python-sims {args.python_sims} --reps {args.reps}"
        ),
        (
            f"# {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, commit {code_version()}, load average "
            f"{' '.join(f'{v:.1f}' for v in os.getloadavg())} ({os.cpu_count()} cores); sims/s: median of reps; "
            "ratio: median of per-rep ratios [range]"
        ),
    ]
    print("\n".join(lines), flush=True)

    def emit(line: str) -> None:
        print(line, flush=True)
        lines.append(line)

    rs = load_problem("rocksample_7_8")
    dense_model = _DenseRows(rs.model.n, rs.model.rocks)  # the layout the baseline's kernel reads
    with tempfile.TemporaryDirectory() as tmp:
        old = baseline_loop(args.baseline, Path(tmp))
        for name in PLAIN:
            problem = load_problem(name)
            model = dense_model if name == "rocksample_7_8" else problem.model
            call = loop_case(model, problem, args.sims)
            rates = alternate(
                {"before": lambda f=call: f(old, True), "today": lambda f=call: f(simulate, False)},
                args.sims,
                args.reps,
            )
            emit(_ratio_line(f"plain {name} ({args.baseline} -> today)", ("before", "today"), rates))
    for name in ("rocksample_7_8", "rocksample_11_11"):
        p = load_problem(name)
        dense = loop_case(_DenseRows(p.model.n, p.model.rocks), p, args.sims)
        bits = loop_case(p.model, p, args.sims)
        rates = alternate(
            {"dense": lambda f=dense: f(simulate, False), "bits": lambda f=bits: f(simulate, False)},
            args.sims,
            args.reps,
        )
        emit(_ratio_line(f"{name} rows (today's kernel)", ("dense", "bits"), rates))
    big = load_problem("rocksample_15_15")
    py, comp = engine_case(big, "python", args.python_sims), engine_case(big, "compiled", args.sims)
    rates = {"python": [], "compiled": []}
    py(), comp()  # untimed: compile / load
    for _ in range(max(3, args.reps // 3)):  # the Python engine is slow: fewer reps, alternated
        for name, f, n in (("python", py, args.python_sims), ("compiled", comp, args.sims)):
            t0 = time.perf_counter()
            f()
            rates[name].append(n / (time.perf_counter() - t0))
    emit(_ratio_line("rocksample_15_15 POMCP as published", ("python", "compiled"), rates))
    emit(f"# load average at the end {' '.join(f'{v:.1f}' for v in os.getloadavg())}")
    if args.out is not None:
        atomic_write_text(args.out, "\n".join(lines) + "\n")
        print(f"written to {args.out}")


if __name__ == "__main__":
    main()
