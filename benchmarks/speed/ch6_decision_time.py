"""Seconds per decision of seed Ch.6's planners at the seed's budget (2×10^5 trials per step), compiled.

The two planners of conf/experiment/ch6_uav.yaml, with their configs' engine settings
(conf/planner/cont_momdp.yaml, conf/planner/ba_momdp.yaml: depth 40, UCB1 c = 300): POMCP on the
cont-MOMDP with a 200-particle filter and BAMCP on the BA-MOMDP, from the start state of the
UAV with n_t = 5.  For each, the compiled engine plans ``--budget`` simulations (median of
``--reps`` fresh searches, after one untimed call that loads the kernel), and the Python engine
``--python-budget`` ones in the same process, so the ratio of simulation rates is side by side.

    python benchmarks/speed/ch6_decision_time.py                      # 2e5 compiled, 5000 Python
    python benchmarks/speed/ch6_decision_time.py --budget 20000 --reps 2
"""

from __future__ import annotations

import argparse
import statistics

import yaml

from hybridsa.domains.uav_continuous import (
    ba_momdp_belief,
    cont_momdp_belief,
    cont_momdp_model,
    make_uav_ba_momdp,
    make_uav_continuous_problem,
)
from hybridsa.experiments.repo import CONF_DIR
from hybridsa.planners.search.compiled import CompiledMCTS
from hybridsa.planners.search.mcts import MCTS, MCTSSettings

CONF = CONF_DIR / "planner"


def settings_of(planner: str, seed: int) -> MCTSSettings:
    st = yaml.safe_load((CONF / f"{planner}.yaml").read_text())["settings"]
    return MCTSSettings(seed=seed, **st)


def planners(n_t: float):
    p = make_uav_continuous_problem(n_t=n_t)
    return {
        "cont_momdp (POMCP, particle filter)": ("cont_momdp", cont_momdp_model(p), cont_momdp_belief(p, seed=0)),
        "ba_momdp (BAMCP, (θ̃, λ) belief)": ("ba_momdp", make_uav_ba_momdp(p), ba_momdp_belief(p)),
    }, p


def timed(engine, model, cfg, s0, belief, budget, reps):
    runs = [engine(model, settings_of(cfg, rep)).plan(s0, belief, budget) for rep in range(reps)]
    sec = statistics.median(r.seconds for r in runs)
    return sec, budget / sec, statistics.median(r.info.get("tree_nodes", 0) for r in runs)


def main(argv=None) -> list[dict]:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--budget", type=int, default=200_000)
    ap.add_argument("--python-budget", type=int, default=5000)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--n-t", type=float, default=5.0)
    args = ap.parse_args(argv)
    table, p = planners(args.n_t)
    rows = []
    for name, (cfg, model, belief) in table.items():
        CompiledMCTS(model, settings_of(cfg, 0)).plan(p.initial_state, belief, 10)  # load the kernel
        c_sec, c_rate, nodes = timed(CompiledMCTS, model, cfg, p.initial_state, belief, args.budget, args.reps)
        _p_sec, p_rate, _ = timed(MCTS, model, cfg, p.initial_state, belief, args.python_budget, args.reps)
        rows.append(
            {
                "planner": name,
                "compiled_s": c_sec,
                "compiled_rate": c_rate,
                "nodes": nodes,
                "python_rate": p_rate,
                "python_s_at_budget": args.budget / p_rate,
            }
        )
    print(
        f"{'planner':<36} {'compiled s/decision':>19} {'sims/s':>9} {'nodes':>8} {'Python sims/s':>13} "
        f"{'ratio':>6} {'Python s (est.)':>15}"
    )
    for r in rows:
        print(
            f"{r['planner']:<36} {r['compiled_s']:19.2f} {r['compiled_rate']:9.0f} {r['nodes']:8.0f} "
            f"{r['python_rate']:13.0f} {r['compiled_rate'] / r['python_rate']:6.1f} {r['python_s_at_budget']:15.1f}"
        )
    print(
        f"budget {args.budget} simulations compiled, {args.python_budget} Python (its seconds at the full "
        "budget are extrapolated from its rate)"
    )
    return rows


if __name__ == "__main__":
    main()
