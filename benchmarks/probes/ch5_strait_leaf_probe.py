"""Probe: which leaf and UCB1 constant c let BAMCP reach the goal on the SeaGrid strait (issue #17)?

BAMCP on the exact HP² belief, compiled back end, the Table 1 budget (seconds per decision, the real
belief update charged to the next decision: equal total time), depth 40, tree re-use. Leaves:

* ``goal``   -- GoalDistance (the Ch.5 configs before issue #17): -steps to the goal in the support graph;
* ``value``  -- ValueTable of the prior-mean-θ MDP (``hybridsa/planners/search/value_leaf.py``), θ-free;
* ``blind``  -- ValueTable of the best θ-blind stationary policy, averaged over 64 prior draws;
* ``meanclair`` -- ValueTable of E_θ[V*_θ] over the same draws (optimistic);
* ``rollout``-- uniformly random rollouts (the seed's BAMCP).

Every (leaf, c) runs the same seeds (common random numbers). Prints and writes, per cell, the mean
cost ± s.e., the goal rate (reached the goal), the failure rate (grounded or timed out) and the
simulations per decision.

    python benchmarks/probes/ch5_strait_leaf_probe.py --episodes 8 --budget 0.05 \
        --json benchmarks/results/ch5_strait_leaf_probe.json
    python benchmarks/probes/ch5_strait_leaf_probe.py --episodes 8 --sims 2000 --leaves value,meanclair,goal --c 2 \
        --json benchmarks/results/ch5_strait_leaf_probe.json      # appends (load-independent budget)

Results (docs/ch5.md): only ``value`` reaches the goal (6/8 at 0.05 s, 5/8 at 2,000 simulations).
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from hybridsa.domains.seagrid import make_seagrid_field_problem
from hybridsa.planners.make import mcts
from hybridsa.planners.search.evaluators import RandomRollout, ValueTable
from hybridsa.planners.search.goal_distance import GoalDistance
from hybridsa.planners.search.mcts import MCTSSettings
from hybridsa.planners.search.value_leaf import theta_free_values
from hybridsa.runs.episodes import run_episode


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=8)
    ap.add_argument("--budget", type=float, default=0.05, help="seconds per decision")
    ap.add_argument(
        "--sims",
        type=int,
        default=None,
        help="simulations per decision instead of seconds (load-independent; no time charged)",
    )
    ap.add_argument("--leaves", default="goal,value,rollout")
    ap.add_argument("--c", default="2,5,10,20", help="UCB1 constants")
    ap.add_argument("--depth", type=int, default=40)
    ap.add_argument("--json", default=None)
    ap.add_argument("--seed0", type=int, default=0, help="first episode seed")
    a = ap.parse_args()
    p = make_seagrid_field_problem(field="strait")
    tables = {"value": "prior_mean", "blind": "blind_policy", "meanclair": "mean_clairvoyant"}
    leaves = {"goal": GoalDistance, "rollout": RandomRollout}
    for name, kind in tables.items():
        if name in a.leaves.split(","):
            t0 = time.perf_counter()
            V = theta_free_values(p, kind)
            print(
                f"{name} leaf ({kind}): value at the start {V[p.initial_state]:.2f} ({time.perf_counter() - t0:.1f} s)"
            )
            leaves[name] = lambda V=V: ValueTable(V)
    cells = []
    for leaf in a.leaves.split(","):
        for c in (float(v) for v in a.c.split(",")):
            t0 = time.perf_counter()
            runs = [
                run_episode(
                    p,
                    mcts(
                        p,
                        seed,
                        MCTSSettings(max_depth=a.depth, exploration=c),
                        evaluator=leaves[leaf](),
                        backend="compiled",
                    ),
                    a.sims if a.sims else a.budget,
                    seed,
                    charge_belief_update=not a.sims,
                )
                for seed in range(a.seed0, a.seed0 + a.episodes)
            ]
            cost = np.array([-r.ret for r in runs])
            # Reached the goal: neither grounded nor timed out (run_episode marks both failed).
            cell = {
                "leaf": leaf,
                "c": c,
                "episodes": a.episodes,
                "budget": a.sims or a.budget,
                "budget_unit": "simulations" if a.sims else "seconds",
                "mean_cost": float(cost.mean()),
                "sem": float(cost.std(ddof=1) / np.sqrt(len(cost))),
                "goal_rate": float(np.mean([not r.failed for r in runs])),
                "failure_rate": float(np.mean([r.failed for r in runs])),
                "sims_per_decision": float(np.mean([r.simulations for r in runs])),
                "costs": cost.tolist(),
                "wall_s": time.perf_counter() - t0,
            }
            cells.append(cell)
            print(
                f"{leaf:>8} c={c:<5g} cost {cell['mean_cost']:5.1f} ± {cell['sem']:4.1f}  goal "
                f"{cell['goal_rate']:.2f}  sims/dec {cell['sims_per_decision']:6.0f}  ({cell['wall_s']:.0f} s)",
                flush=True,
            )
    if a.json:
        old = []
        try:
            with open(a.json) as f:
                old = [
                    c
                    for c in json.load(f)["cells"]
                    if (c["leaf"], c["c"], c["budget"]) not in {(n["leaf"], n["c"], n["budget"]) for n in cells}
                ]
        except FileNotFoundError:
            pass
        cells = old + cells  # several invocations (leaf groups) append to one file
        with open(a.json, "w") as f:
            json.dump(
                {
                    "domain": "seagrid_strait",
                    "planner": "BAMCP, exact HP² belief, compiled",
                    "depth": a.depth,
                    "equal_total_time": True,
                    "cells": cells,
                },
                f,
                indent=1,
            )


if __name__ == "__main__":
    main()
