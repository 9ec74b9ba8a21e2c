"""Ch.7 speed: sims/s of the joint BAMCP (K = 2, 3) and of a bid search, and what processes buy.

    python benchmarks/speed/ch7_timing.py [--sims 20000]

Prints the joint model's time per decision at the seed's 150,000 trials (extrapolated from the
measured rate) and the bidding system's wall time per decision serial vs parallel at a few budgets.
"""

from __future__ import annotations

import argparse
import time

from hybridsa.domains.navigation import make_navigation_problem
from hybridsa.domains.sequential_tasks import make_sequential_problem
from hybridsa.planners.make import mcts
from hybridsa.planners.search.bidding import make_bidding_planner
from hybridsa.planners.search.mcts import MCTSSettings
from hybridsa.types import Budget


def joint_rate(K: int, sims: int) -> float:
    p = make_sequential_problem(K, 10)
    search = mcts(p, 0, MCTSSettings(max_depth=10, exploration=1.0), backend="python")
    t0 = time.perf_counter()
    res = search.plan(p.initial_state, p.prior, Budget(simulations=sims), steps_left=10)
    return res.simulations / (time.perf_counter() - t0)


def bidding_wall(problem, sims: int, parallel: bool, reps: int = 5) -> float:
    pl = make_bidding_planner(
        problem,
        0,
        MCTSSettings(exploration=0.5),
        alpha=0.5,
        horizon=2 if problem.name.startswith("seq") else 1,
        parallel=parallel,
        workers=2,
    )
    pl.plan(problem.initial_state, problem.prior, Budget(simulations=sims))  # warm the pool
    t0 = time.perf_counter()
    for _ in range(reps):
        pl.plan(problem.initial_state, problem.prior, Budget(simulations=sims))
    pl.close()
    return (time.perf_counter() - t0) / reps


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sims", type=int, default=20000)
    args = ap.parse_args()
    for K in (2, 3):
        rate = joint_rate(K, args.sims)
        print(f"joint BAMCP K={K}: {rate:,.0f} sims/s -> 150,000 trials per decision = {150000 / rate:.1f} s")
    for name, p in (
        ("seq 2x10", make_sequential_problem(2, 10)),
        ("nav fixed K=4", make_navigation_problem("fixed", 4, map_seed=0)),
    ):
        for sims in (400, 4000, 40000):
            # serial: each robot gets sims / K; parallel (2 workers): each gets 2 sims / K -> same wall
            # time ideally, twice the search per robot.  Compare wall time at equal per-robot search:
            ser = bidding_wall(p, sims, parallel=False)
            par = bidding_wall(p, sims // 2, parallel=True)
            print(
                f"bidding {name}: {sims // p.model.K} sims per robot: serial {ser * 1e3:.1f} ms, "
                f"2 processes {par * 1e3:.1f} ms per decision (speed-up {ser / par:.2f}x)"
            )


if __name__ == "__main__":
    main()
