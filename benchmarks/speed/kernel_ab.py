"""The one compiled search loop against the three loops it replaced, alternated in one process.

A restructuring of the kernel (hybridsa/planners/search/compiled/kernel.py) must not cost speed.  This script loads the old
loops from a git commit (``kernel.py``, ``guided_kernel.py``, ``bid_kernel.py`` as they were there, imported under
other module names beside today's package: their helpers, ``hidden``, ``net``, ``poly``, ``rng``, ``belief``,
``net_memo``, are today's and unchanged), builds each search with today's planner, and times the loop itself: the
same root samples, a fresh tree of room enough, the same random stream, old and new alternating rep by rep.  It
prints each workload's simulations per second (median over reps) and the new/old ratio: the median of the per-rep
ratios, with their range.  Why in one process: two processes on the shared 2-core machine differed by ±30 %.

Workloads (a fresh tree per search from the start state; depth 20, c = 1, random rollouts as
benchmarks/speed/throughput.py; guided and bid search with their configs' settings):

* ``tiger``, ``uav`` (categorical), ``grid5`` (Bernstein polynomial), ``seq_3x10`` (joint multi-robot,
  polynomial), ``uav_continuous`` (particles, θ drifting in the kernel): the plain loop;
* ``guided_tiger``, ``guided_uav``: guided search with a random 64x2 net (benchmarks/speed/guided_throughput.py's);
* ``bid_seq_3x10``: robot 0's bid search (θ-expected rewards; benchmarks/speed/ch7_compiled.py's settings).

    python benchmarks/speed/kernel_ab.py --baseline 4452857 --reps 15 --out benchmarks/results/kernel_ab.txt
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from hybridsa.experiments.repo import REPO_ROOT

ROOT = REPO_ROOT
WORKLOADS = ["tiger", "uav", "grid5", "seq_3x10", "uav_continuous", "guided_tiger", "guided_uav", "bid_seq_3x10"]
_OLD = {"plain": "kernel.py", "guided": "guided_kernel.py", "bid": "bid_kernel.py"}
_NO_CAP = np.int64(2**62)


def old_loops(commit: str, folder: Path) -> dict:
    """``{"plain": simulate, "guided": simulate_guided, "bid": simulate_bid}`` as they were at ``commit``."""
    loops = {}
    for kind, name in _OLD.items():
        src = subprocess.run(
            ["git", "-C", str(ROOT), "show", f"{commit}:hybridsa/planners/search/compiled/{name}"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        # poly_at moved to hybridsa/models/outcome_poly.py (the particle likelihood shares it), unchanged
        src = src.replace("hybridsa.planners.search.compiled.poly", "hybridsa.models.outcome_poly")
        path = folder / f"baseline_{name}"
        path.write_text(src)
        spec = importlib.util.spec_from_file_location(f"baseline_{kind}_loop", path)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        loops[kind] = getattr(mod, {"plain": "simulate", "guided": "simulate_guided", "bid": "simulate_bid"}[kind])
    return loops


def _problem(domain: str):
    from hydra import compose, initialize_config_dir
    from hydra.utils import instantiate

    from hybridsa.experiments.config import register_configs

    register_configs()
    with initialize_config_dir(version_base="1.3", config_dir=str(ROOT / "conf")):
        cfg = compose("eval", overrides=[f"domain={domain}"])
    return instantiate(cfg.domain.factory)


def _fresh(planner, s0):
    planner.tree.clear()
    planner.tree.new_root(s0)
    return planner.tree


def plain_case(domain: str, sims: int):
    """``(new_call, old_call)`` closures: one search of ``sims`` simulations each, on fresh trees."""
    from hybridsa.planners.search.compiled import CompiledMCTS
    from hybridsa.planners.search.compiled.rng import new_state
    from hybridsa.planners.search.mcts import MCTSSettings

    p = _problem(domain)
    pl = CompiledMCTS(p.model, MCTSSettings(max_depth=20, exploration=1.0, seed=0), capacity=sims + 2)
    s0 = pl.lowered.state_id(p.initial_state)
    xs, th = pl.lowered.sample_root(p.prior, np.random.default_rng(0), sims)
    gamma = float(pl.discount)

    def new(loop):
        t = _fresh(pl, s0)
        return loop(
            pl._m,
            t.arrays(),
            pl._ev,
            None,
            None,
            None,
            None,
            s0,
            xs,
            th,
            sims,
            20,
            gamma,
            1.0,
            False,
            _NO_CAP,
            new_state(7),
        )

    def old(loop):
        t = _fresh(pl, s0)
        return loop(
            tuple(pl._m),
            tuple(t.arrays())[:10],
            tuple(pl._ev),
            s0,
            xs,
            th,
            sims,
            20,
            gamma,
            1.0,
            False,
            _NO_CAP,
            new_state(7),
        )

    return new, old


def guided_case(domain: str, sims: int):
    import torch

    from hybridsa.learn.features import FeatureEncoder, FeatureSpec
    from hybridsa.learn.guide import Guide
    from hybridsa.learn.guided import guided_mcts
    from hybridsa.learn.nets import BeliefNet, NetConfig, NumpyNet
    from hybridsa.planners.search.compiled.net_memo import new_memo
    from hybridsa.planners.search.compiled.rng import new_state
    from hybridsa.planners.search.mcts import MCTSSettings

    p = _problem(domain)
    steps_left = p.max_steps if p.finite_horizon else None
    depth = min(20, steps_left or 20)
    enc = FeatureEncoder(p.model, p.prior, FeatureSpec(max_togo=depth), p.initial_state)
    torch.manual_seed(0)
    net = BeliefNet(enc.size, p.model.num_actions, NetConfig(64, 2, "relu"))
    net.value_scale.fill_(float(np.abs(p.model.lower().out_reward).max()))
    settings = MCTSSettings(max_depth=20, exploration=20.0, selection="puct", final="visits")
    pl = guided_mcts(p, 0, settings, guide=Guide(NumpyNet(net), enc), prior_mix=0.1, backend="compiled")
    pl.plan(p.initial_state, p.prior, 10, steps_left=steps_left)  # resolves the net
    pl.tree = type(pl.tree)(pl.lowered.num_actions, pl.lowered.num_observations, pl.lowered.num_hidden, sims + 2)
    s0 = pl.lowered.state_id(p.initial_state)
    xs, th = pl.lowered.sample_root(p.prior, np.random.default_rng(0), sims)
    gamma, L = float(pl.discount), pl.lowered

    def root():
        t = _fresh(pl, s0)
        t.node_belief[0] = p.prior.probs
        pl._root_prior(s0, depth)
        pl._memo = new_memo(1 << 12, L.num_hidden, L.num_actions)
        return t

    def new(loop):
        t = root()
        _, guide = pl._kernel_extras()
        return loop(
            pl._m,
            t.arrays(),
            pl._ev,
            None,
            guide,
            None,
            None,
            s0,
            xs,
            th,
            sims,
            depth,
            gamma,
            20.0,
            True,
            _NO_CAP,
            new_state(7),
        )

    def old(loop):
        t = root()
        return loop(
            tuple(pl._m),
            pl._out_p,
            tuple(t.arrays())[:10],
            t.node_belief,
            t.edge_prior,
            pl._net,
            pl._feats,
            s0,
            xs,
            sims,
            depth,
            gamma,
            20.0,
            True,
            pl.prior_mix,
            _NO_CAP,
            new_state(7),
            pl._memo,
            pl._counts,
            pl.rollout_steps,
        )

    return new, old


def bid_case(sims: int):
    from hybridsa.domains.sequential_tasks import make_sequential_problem
    from hybridsa.planners.search.bidding import BiddingPlanner, BiddingSettings, _search
    from hybridsa.planners.search.compiled import bid
    from hybridsa.planners.search.compiled.rng import new_state
    from hybridsa.planners.search.mcts import MCTSSettings
    from hybridsa.types import Budget

    p = make_sequential_problem(num_robots=3, num_tasks=10)
    settings = BiddingSettings(
        backend="compiled", alpha=0.5, horizon=2, search=MCTSSettings(max_depth=50, exploration=0.5, reuse_tree=False)
    )
    made = []
    real = bid.CompiledBidSearch

    class Recording(real):  # the bid search _search builds, and the belief it plans with
        def plan(self, s, belief, budget, steps_left=None):
            made.append((self, belief))
            return super().plan(s, belief, budget, steps_left)

    bid.CompiledBidSearch = Recording  # _search imports it from there at each call
    try:
        _search(BiddingPlanner(p.model, settings), 0, p.initial_state[0], p.prior, Budget(simulations=10), 2, 0)
    finally:
        bid.CompiledBidSearch = real
    pl, belief = made[-1]
    pl.tree = type(pl.tree)(pl.lowered.num_actions, pl.lowered.num_observations, sims + 2)
    xs, th = pl.lowered.sample_root(belief, np.random.default_rng(0), sims)
    gamma, b = float(pl.discount), pl._bonus
    c = float(settings.search.exploration)

    def new(loop):
        t = _fresh(pl, 0)
        return loop(
            pl._m, t.arrays(), pl._ev, b, None, None, None, 0, xs, th, sims, 2, gamma, c, False, _NO_CAP, new_state(7)
        )

    def old(loop):
        t = _fresh(pl, 0)
        m = tuple(pl._m) + (b.row_bonus, b.row_horizon, b.out_v, b.out_gate, b.expected)
        return loop(
            m, tuple(t.arrays())[:10], tuple(pl._ev), 0, xs, th, sims, 2, gamma, c, False, _NO_CAP, new_state(7)
        )

    return new, old


def case(workload: str, sims: int):
    """``(kind of old loop, new_call, old_call)``."""
    if workload.startswith("guided_"):
        return ("guided", *guided_case(workload.removeprefix("guided_"), sims))
    if workload.startswith("bid_"):
        return ("bid", *bid_case(sims))
    return ("plain", *plain_case(workload, sims))


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", default="4452857", help="the commit whose loops are the baseline")
    ap.add_argument("--sims", type=int, default=20000)
    ap.add_argument("--reps", type=int, default=15)
    ap.add_argument("--workloads", nargs="+", default=WORKLOADS, choices=WORKLOADS)
    ap.add_argument("--out", type=Path)
    args = ap.parse_args(argv)
    from hybridsa.planners.search.compiled.kernel import simulate

    head = subprocess.run(
        ["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True, text=True, check=True
    ).stdout.strip()
    lines = [
        f"# python benchmarks/speed/kernel_ab.py --baseline {args.baseline} --sims {args.sims} --reps {args.reps}",
        (
            f"# new: {head} (kernel.py's one loop, know=None); old: {args.baseline}'s kernel.py / guided_kernel.py / "
            "bid_kernel.py, alternated rep by rep in one process"
        ),
        (
            f"# {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, load average {os.getloadavg()[0]:.1f} "
            f"({os.cpu_count()} cores); sims/s of the loop alone (median of reps); ratio: median of per-rep new/old"
        ),
        f"{'workload':<16} {'old sims/s':>12} {'new sims/s':>12} {'new/old':>8}  range",
    ]
    print("\n".join(lines), flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        loops = old_loops(args.baseline, Path(tmp))
        for w in args.workloads:
            kind, new, old = case(w, args.sims)
            n_new, n_old = new(simulate), old(loops[kind])  # compile / load both, untimed
            assert n_new == n_old == args.sims, (w, n_new, n_old)
            rates = {"new": [], "old": []}
            for rep in range(args.reps):
                for name, call, loop in (("new", new, simulate), ("old", old, loops[kind]))[:: 1 if rep % 2 else -1]:
                    t0 = time.perf_counter()
                    call(loop)
                    rates[name].append(args.sims / (time.perf_counter() - t0))
            ratios = [a / b for a, b in zip(rates["new"], rates["old"])]
            line = (
                f"{w:<16} {statistics.median(rates['old']):>12,.0f} {statistics.median(rates['new']):>12,.0f} "
                f"{statistics.median(ratios):>8.3f}  [{min(ratios):.3f}, {max(ratios):.3f}]"
            )
            print(line, flush=True)
            lines.append(line)
    if args.out:
        args.out.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    sys.exit(main())
