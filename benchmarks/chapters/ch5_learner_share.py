"""How much of the value of learning θ a simple learner takes (issue #17), by simulated episodes.

Runs ``--episodes`` seeded episodes (``run_episode``, common random numbers) of the clairvoyant,
the θ-blind (prior-mean) and the certainty-equivalent learner (exact posterior mean plugged in
every step; :class:`hybridsa.planners.baselines.theta_baselines.CertaintyEquivalentPlanner`), and prints
mean cost ± s.e. and the learner's share ``(blind - learner) / (blind - clairvoyant)``.

    python benchmarks/chapters/ch5_learner_share.py [--domain seagrid_strait] [--episodes 40]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from hybridsa.domains.grid5 import make_grid5_hard_problem, make_grid5_problem
from hybridsa.domains.seagrid import make_seagrid_field_problem
from hybridsa.planners.baselines.theta_baselines import (
    CertaintyEquivalentPlanner,
    ClairvoyantPlanner,
    ThetaBlindPlanner,
)
from hybridsa.runs.episodes import run_episode

DOMAINS = {
    "seagrid_gyre": lambda: make_seagrid_field_problem("gyre"),
    "seagrid_strait": lambda: make_seagrid_field_problem("strait"),
    "grid5": make_grid5_problem,
    "grid5_hard": make_grid5_hard_problem,
}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--domain", default="seagrid_strait", choices=sorted(DOMAINS))
    ap.add_argument("--episodes", type=int, default=40)
    args = ap.parse_args(argv)
    p = DOMAINS[args.domain]()
    cost = {}
    t0 = time.perf_counter()
    for name, planner in (
        ("clairvoyant", ClairvoyantPlanner(p)),
        ("theta_blind", ThetaBlindPlanner(p)),
        ("certainty_equivalent", CertaintyEquivalentPlanner(p)),
    ):
        cost[name] = np.array([-run_episode(p, planner, None, seed=k).ret for k in range(args.episodes)])
    print(f"{args.domain}: {args.episodes} episodes ({time.perf_counter() - t0:.0f} s)")
    for k, v in cost.items():
        print(f"  {k:<22s} cost {v.mean():6.2f} ± {v.std(ddof=1) / np.sqrt(len(v)):.2f}")
    gap = cost["theta_blind"] - cost["clairvoyant"]
    took = cost["theta_blind"] - cost["certainty_equivalent"]
    print(
        f"  learner's share of the blind-clairvoyant gap: {took.mean() / gap.mean():.2f} "
        f"(gap {gap.mean():.2f} ± {gap.std(ddof=1) / np.sqrt(len(gap)):.2f})"
    )


if __name__ == "__main__":
    main()
