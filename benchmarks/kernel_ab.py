"""The compiled search loop, one checkout against another: simulations per second, alternated in one run.

A restructuring of the kernel (hybridsa/planners/compiled/kernel.py) must not cost speed.  This script runs the
same searches on two checkouts of the repository, alternating which goes first round by round, each in a fresh
process (``PYTHONPATH`` set to the checkout), and prints the candidate/baseline ratio per workload: the median of
the per-round ratios, with their range.  A process's first search of each workload is untimed (it loads or
compiles the kernel); the compile and first-call costs are benchmarks/compile_time.py's.

Workloads (a fresh tree per search from the start state; depth 20, c = 1, random rollouts, as
benchmarks/throughput.py; the guided and bid searches with their configs' settings):

* ``tiger``, ``uav`` (categorical), ``grid5`` (Bernstein polynomial), ``seq_3x10`` (joint multi-robot,
  polynomial), ``uav_continuous`` (particles, θ drifting in the kernel): the plain loop;
* ``guided_tiger``, ``guided_uav``: guided search with a random 64x2 net (benchmarks/guided_throughput.py's);
* ``bid_seq_3x10``: robot 0's bid search (the θ-expected-reward step, benchmarks/ch7_compiled.py's settings).

    git worktree add /tmp/base <commit>
    python benchmarks/kernel_ab.py --baseline /tmp/base --rounds 7 --out benchmarks/results/kernel_ab.txt
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
WORKLOADS = ["tiger", "uav", "grid5", "seq_3x10", "uav_continuous", "guided_tiger", "guided_uav", "bid_seq_3x10"]


def _problem(domain: str):
    from hydra import compose, initialize_config_dir
    from hydra.utils import instantiate

    from hybridsa.experiments.config import register_configs

    register_configs()
    with initialize_config_dir(version_base="1.3", config_dir=str(Path.cwd() / "conf")):
        cfg = compose("eval", overrides=[f"domain={domain}"])
    return instantiate(cfg.domain.factory)


def _plain(domain: str, sims: int, reps: int) -> float:
    from hybridsa.planners.compiled import CompiledMCTS
    from hybridsa.planners.mcts import MCTSSettings

    p = _problem(domain)
    rates = []
    for rep in range(reps + 1):
        res = CompiledMCTS(p.model, MCTSSettings(max_depth=20, exploration=1.0, seed=rep)).plan(
            p.initial_state, p.prior, sims)
        rates.append(res.simulations / res.seconds)
    return statistics.median(rates[1:])


def _guided(domain: str, sims: int, reps: int) -> float:
    import numpy as np
    import torch

    from hybridsa.learn.features import FeatureEncoder, FeatureSpec
    try:
        from hybridsa.learn.guide import Guide
    except ImportError:  # a baseline checkout from before hybridsa/learn/guide.py
        from hybridsa.learn.guided import Guide
    from hybridsa.learn.guided import guided_mcts
    from hybridsa.learn.nets import BeliefNet, NetConfig, NumpyNet
    from hybridsa.planners.mcts import MCTSSettings

    p = _problem(domain)
    steps_left = p.max_steps if p.finite_horizon else None
    enc = FeatureEncoder(p.model, p.prior, FeatureSpec(max_togo=min(20, steps_left or 20)), p.initial_state)
    torch.manual_seed(0)
    net = BeliefNet(enc.size, p.model.num_actions, NetConfig(64, 2, "relu"))
    net.value_scale.fill_(float(np.abs(p.model.lower().out_reward).max()))
    net = NumpyNet(net)
    settings = MCTSSettings(max_depth=20, exploration=20.0, selection="puct", final="visits")
    rates = []
    for rep in range(reps + 1):
        planner = guided_mcts(p, rep, settings, guide=Guide(net, enc), prior_mix=0.1, backend="compiled")
        res = planner.plan(p.initial_state, p.prior, sims, steps_left=steps_left)
        assert res.info["engine"] == "compiled"
        rates.append(res.simulations / res.seconds)
    return statistics.median(rates[1:])


def _bid(sims: int, reps: int) -> float:
    from hybridsa.domains.sequential_tasks import make_sequential_problem
    from hybridsa.planners.bidding import BiddingPlanner, BiddingSettings, _search
    from hybridsa.planners.mcts import MCTSSettings
    from hybridsa.types import Budget

    p = make_sequential_problem(num_robots=3, num_tasks=10)
    settings = BiddingSettings(backend="compiled", alpha=0.5, horizon=2,
                               search=MCTSSettings(max_depth=50, exploration=0.5, reuse_tree=False))
    planner = BiddingPlanner(p.model, settings)
    rates = []
    for rep in range(reps + 1):
        _, _, n, s, engine = _search(planner, 0, p.initial_state[0], p.prior, Budget(simulations=sims), 2, rep)
        assert engine == "compiled"
        rates.append(n / s)
    return statistics.median(rates[1:])


def measure(sims: int, reps: int, workloads: list[str]) -> dict:
    """``{workload: median sims/s}`` of this process's checkout (the worker side)."""
    out = {}
    for w in workloads:
        if w.startswith("guided_"):
            out[w] = _guided(w.removeprefix("guided_"), sims, reps)
        elif w.startswith("bid_"):
            out[w] = _bid(sims, reps)
        else:
            out[w] = _plain(w, sims, reps)
    return out


def _run_worker(checkout: Path, sims: int, reps: int, workloads: list[str]) -> dict:
    env = dict(os.environ, PYTHONPATH=str(checkout))
    cmd = [sys.executable, str(Path(__file__).resolve()), "--worker", "--sims", str(sims), "--reps", str(reps),
           "--workloads", *workloads]
    done = subprocess.run(cmd, cwd=checkout, env=env, capture_output=True, text=True)
    if done.returncode:
        raise RuntimeError(f"the worker on {checkout} failed:\n{done.stderr[-3000:]}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def _commit(checkout: Path) -> str:
    got = subprocess.run(["git", "-C", str(checkout), "rev-parse", "--short", "HEAD"], capture_output=True, text=True)
    dirty = subprocess.run(["git", "-C", str(checkout), "status", "--porcelain", "--untracked-files=no"],
                           capture_output=True, text=True).stdout.strip()
    return got.stdout.strip() + (" + uncommitted changes" if dirty else "")


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", type=Path, help="a checkout of the baseline commit (git worktree add ...)")
    ap.add_argument("--candidate", type=Path, default=ROOT)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--sims", type=int, default=3000)
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--workloads", nargs="+", default=WORKLOADS, choices=WORKLOADS)
    ap.add_argument("--out", type=Path)
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.worker:
        print(json.dumps(measure(args.sims, args.reps, args.workloads)))
        return
    if args.baseline is None:
        ap.error("--baseline is required")
    sides = {"baseline": args.baseline.resolve(), "candidate": args.candidate.resolve()}
    for side in sides.values():  # compile both kernels once, untimed
        _run_worker(side, 50, 1, args.workloads)
    got = {name: [] for name in sides}
    for rnd in range(args.rounds):
        order = list(sides) if rnd % 2 == 0 else list(sides)[::-1]
        for name in order:
            got[name].append(_run_worker(sides[name], args.sims, args.reps, args.workloads))
        print(f"round {rnd + 1}/{args.rounds} done", file=sys.stderr, flush=True)
    lines = [f"# python benchmarks/kernel_ab.py --baseline <{_commit(sides['baseline'])}> --rounds {args.rounds} "
             f"--sims {args.sims} --reps {args.reps} --workloads {' '.join(args.workloads)}",
             f"# candidate {_commit(sides['candidate'])}; {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, "
             f"load average {os.getloadavg()[0]:.1f} at the end ({os.cpu_count()} cores)",
             "# ratio = median over rounds of candidate/baseline sims/s in the same round (range in brackets)",
             f"{'workload':<16} {'baseline sims/s':>16} {'candidate sims/s':>17} {'ratio':>7}  range"]
    for w in args.workloads:
        base = [r[w] for r in got["baseline"]]
        cand = [r[w] for r in got["candidate"]]
        ratios = [c / b for c, b in zip(cand, base)]
        lines.append(f"{w:<16} {statistics.median(base):>16,.0f} {statistics.median(cand):>17,.0f} "
                     f"{statistics.median(ratios):>7.3f}  [{min(ratios):.3f}, {max(ratios):.3f}]")
    print("\n".join(lines))
    if args.out:
        args.out.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
