"""Ch.7 on the compiled back end: the joint HPP-MDP baseline and each robot's bid search.

Side by side in one process (ratios are what carries across machines):

* **lowering** of the joint model per Ch.7 domain: joint states, outcomes, bytes, build seconds,
  or the refusal (then the joint baseline runs on the Python engine);
* **joint BAMCP** at the seed's budget, 1.5e5 simulations per decision (seed Ch.7 §6.1.2):
  seconds per decision compiled (measured) and Python (measured at ``--python-sims`` and scaled
  linearly to 1.5e5, which is optimistic for Python: its tree grows too);
* **bid search**: one robot's BAMCP inside bidding (BonusModel) at ``--bid-sims`` simulations,
  Python vs compiled sims/s and the ratio, and the compiled path's per-bid enumeration cost.

    python benchmarks/speed/ch7_compiled.py                    # all
    python benchmarks/speed/ch7_compiled.py --domains seq_2x10
"""

from __future__ import annotations

import argparse
import statistics
import time
import tracemalloc

from hybridsa.models.joint_lowering import estimate_joint_lowering, lower_joint
from hybridsa.planners.search.bidding import BiddingPlanner, BiddingSettings, _search
from hybridsa.planners.search.compiled import CompiledMCTS
from hybridsa.planners.search.mcts import MCTS, MCTSSettings
from hybridsa.types import Budget, ModelError

SEED_BUDGET = 150_000

DOMAINS = {
    "seq_1x6": ("seq", {"num_robots": 1, "num_tasks": 6}),
    "seq_2x3": ("seq", {"num_robots": 2, "num_tasks": 3}),
    "seq_2x10": ("seq", {"num_robots": 2, "num_tasks": 10}),
    "seq_3x10": ("seq", {"num_robots": 3, "num_tasks": 10}),
    "nav_fixed": ("nav", {"kind": "fixed", "num_robots": 4}),
    "nav_grid_k2": ("nav", {"kind": "grid", "num_robots": 2}),
    "nav_grid_k4": ("nav", {"kind": "grid", "num_robots": 4}),
}
# conf/planner/joint_bamcp.yaml and bidding_{seq,nav}.yaml
JOINT = {"max_depth": 10, "exploration": 1.0}
BID = {
    "seq": {"alpha": 0.5, "horizon": 2, "search": MCTSSettings(max_depth=50, exploration=0.5, reuse_tree=False)},
    "nav": {
        "alpha": 0.99,
        "horizon": 1,
        "rescue_value": "posterior",
        "search": MCTSSettings(max_depth=50, exploration=5.0, reuse_tree=False),
    },
}


def make(name):
    kind, kw = DOMAINS[name]
    if kind == "seq":
        from hybridsa.domains.sequential_tasks import make_sequential_problem

        return kind, make_sequential_problem(**kw)
    from hybridsa.domains.navigation import make_navigation_problem

    return kind, make_navigation_problem(**kw)


def lowering(p) -> dict:
    est = estimate_joint_lowering(p.model)
    t = time.perf_counter()
    try:
        L = lower_joint(p.model)
    except ModelError:
        return {"states": est.states, "outcomes": est.outcomes, "mib": est.bytes / 2**20, "refused": True}
    secs = time.perf_counter() - t
    tracemalloc.start()  # a second, traced build for the peak (tracing slows it down)
    lower_joint(p.model)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    from hybridsa.planners.search.compiled.planner import _LOWERED

    _LOWERED[p.model] = L  # the planners below reuse this lowering
    return {
        "states": est.states,
        "outcomes": len(L.out_s2),
        "mib": est.bytes / 2**20,
        "peak_mib": peak / 2**20,
        "seconds": secs,
        "refused": False,
    }


def joint_decision(p, compiled: bool, sims: int, reps: int) -> float:
    """Median seconds of one fresh joint-BAMCP decision from the start state."""
    times = []
    for rep in range(reps):
        eng = CompiledMCTS if compiled else MCTS
        planner = eng(p.model, MCTSSettings(seed=rep, **JOINT))
        res = planner.plan(p.initial_state, p.prior, sims)
        times.append(res.seconds)
    return statistics.median(times)


def bid_speed(p, kind, backend: str, sims: int, reps: int) -> tuple[float, float]:
    """Median (sims/s, seconds per search) of robot 0's bid search from the start state."""
    planner = BiddingPlanner(p.model, BiddingSettings(backend=backend, **BID[kind]))
    h = BID[kind]["horizon"]
    rates, secs = [], []
    for rep in range(reps):
        t = time.perf_counter()
        _, _, n, s, engine = _search(planner, 0, p.initial_state[0], p.prior, Budget(simulations=sims), h, rep)
        assert engine == backend
        secs.append(time.perf_counter() - t)
        rates.append(n / s)
    return statistics.median(rates), statistics.median(secs)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--domains", nargs="*", default=list(DOMAINS))
    ap.add_argument("--python-sims", type=int, default=5000, help="Python joint budget (scaled to 1.5e5)")
    ap.add_argument("--bid-sims", type=int, nargs="+", default=[2000, 20000])
    ap.add_argument("--reps", type=int, default=3)
    args = ap.parse_args(argv)
    lines = []

    def out(s=""):
        print(s, flush=True)
        lines.append(s)

    out(
        f"{'domain':<12} {'joint states':>13} {'outcomes':>11} {'MiB':>7} {'peak MiB':>8} {'lower s':>7} "
        f"{'py s/dec@1.5e5*':>15} {'co s/dec@1.5e5':>14} {'ratio':>6}"
    )
    bids = []
    for name in args.domains:
        kind, p = make(name)
        lw = lowering(p)
        if lw["refused"]:
            out(
                f"{name:<12} {lw['states']:>13,} {lw['outcomes']:>11,} {lw['mib']:>7.0f} {'refused: runs on Python':>40}"
            )
        else:
            CompiledMCTS(p.model, MCTSSettings(**JOINT)).plan(p.initial_state, p.prior, 10)  # load the kernel
            py = joint_decision(p, False, args.python_sims, 1) * SEED_BUDGET / args.python_sims
            co = joint_decision(p, True, SEED_BUDGET, args.reps)
            out(
                f"{name:<12} {lw['states']:>13,} {lw['outcomes']:>11,} {lw['mib']:>7.1f} {lw['peak_mib']:>8.1f} "
                f"{lw['seconds']:>7.2f} {py:>15.2f} {co:>14.3f} {py / co:>6.1f}"
            )
        bid_speed(p, kind, "compiled", 10, 1)  # load the bid kernel
        speeds = []
        for n in args.bid_sims:
            speeds.append(
                (n, *bid_speed(p, kind, "python", n, args.reps), *bid_speed(p, kind, "compiled", n, args.reps))
            )
        planner = BiddingPlanner(p.model, BiddingSettings(backend="compiled", **BID[kind]))
        bm = planner.bonus_models[0]
        from hybridsa.planners.search.compiled.bid import lower_bid_search
        from hybridsa.planners.solvers.autonomy import autonomy_policy

        t = time.perf_counter()
        bm.set_root(p.prior)
        search = lower_bid_search(bm, p.initial_state[0], autonomy_policy(p.model.robots[0]))
        enum = time.perf_counter() - t
        bids.append((name, speeds, len(search.keys), enum))
    out(f"* Python measured at --python-sims {args.python_sims} and scaled linearly to {SEED_BUDGET:,}.")
    out()
    out("bid search of robot 0 from the start (BonusModel, conf/planner/bidding_*.yaml settings); compiled sims/s")
    out("and s/bid include the per-bid enumeration of the search states; 'enum ms' is one with cold bonus caches")
    out(
        f"{'domain':<12} {'sims':>6} {'py sims/s':>10} {'co sims/s':>10} {'ratio':>6} {'py s/bid':>9} {'co s/bid':>9} "
        f"{'states':>6} {'enum ms':>8}"
    )
    for name, speeds, n, enum in bids:
        for sims, py_r, py_s, co_r, co_s in speeds:
            out(
                f"{name:<12} {sims:>6} {py_r:>10.0f} {co_r:>10.0f} {co_r / py_r:>6.1f} {py_s:>9.4f} {co_s:>9.4f} "
                f"{n:>6} {enum * 1e3:>8.2f}"
            )
    return lines


if __name__ == "__main__":
    main()
