"""How much *can* any planner save over Feng et al.'s deterministic-human MDP on the UAV? (Ch.4 Fig. 2)

For each n_f (correct model, n_f^m = n_f^d) this computes, exactly and without simulation:

* ``V*_H``: the Bayes-optimal SO-SAS value over H decisions (``ExactSolver`` on the belief tree);
  no POMCP run, at any budget, can beat it in expectation;
* ``V_det_H``: the deterministic-human MDP policy's value in the true SO-SAS world over the same H
  decisions (forward dynamic programming over (s, profile, human-task count));
* ``V_sto_H``: the same for the stochastic-human MDP policy (state (s, true profile, sampled profile));
* the probability that the mission is still running after H decisions under each policy, so the
  truncation can be checked (the values are H-step returns; the unfinished mass carries no cost).

``V*_H - V_det_H`` is an upper bound on the expected petrol SO-SAS can save over the
deterministic MDP (up to the unfinished mass): when it is below the 95 % half-width of a
2000-run comparison, the seed's "SO-SAS below the deterministic MDP" cannot show at that n_f.

    python benchmarks/chapters/ch4_optimality_bound.py [--horizon 20] [--n-f 1 2 3 5 7 10 13]

Writes ``benchmarks/results/ch4_optimality_bound.json`` (atomically).
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from hybridsa.domains.uav import make_uav_problem
from hybridsa.experiments.mdp_baseline_values import deterministic_value, stochastic_value
from hybridsa.experiments.repo import BENCHMARK_RESULTS
from hybridsa.experiments.results import atomic_write_text
from hybridsa.planners.solvers.exact import ExactSolver

OUT = BENCHMARK_RESULTS / "ch4_optimality_bound.json"


def bound_row(n_f: float, horizon: int, max_entries: int) -> dict:
    """One n_f: V*_H, the two MDP policies' H-step values and their gaps (return units; petrol = -return)."""
    prob = make_uav_problem(n_f_d=n_f)
    m, s0 = prob.model, prob.initial_state
    x0 = int(prob.sample_hidden(np.random.default_rng(0)))
    t0 = time.perf_counter()
    solver = ExactSolver(m, s0, prob.prior, horizon, max_entries=max_entries)
    v_det, left_det = deterministic_value(m, s0, x0, horizon)
    v_sto, left_sto = stochastic_value(m, s0, x0, horizon)
    return {
        "n_f": n_f,
        "horizon": horizon,
        "V_star": solver.value,
        "V_det": v_det,
        "V_sto": v_sto,
        "max_saving_vs_det": solver.value - v_det,
        "max_saving_vs_sto": solver.value - v_sto,
        "unfinished_det": left_det,
        "unfinished_sto": left_sto,
        "entries": solver.num_entries,
        "seconds": time.perf_counter() - t0,
    }


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--horizon", type=int, default=20)
    ap.add_argument("--n-f", type=float, nargs="+", default=[1, 2, 3, 5, 7, 10, 13])
    ap.add_argument("--max-entries", type=int, default=3_000_000)
    args = ap.parse_args(argv)
    rows = []
    print("n_f  H   V*        V_det     V_sto     V*-V_det  V*-V_sto  P(unfinished det/sto)  entries  s")
    for n_f in args.n_f:
        r = bound_row(n_f, args.horizon, args.max_entries)
        rows.append(r)
        print(
            f"{n_f:<4g} {r['horizon']:<3d} {r['V_star']:<9.3f} {r['V_det']:<9.3f} {r['V_sto']:<9.3f} "
            f"{r['max_saving_vs_det']:<9.3f} {r['max_saving_vs_sto']:<9.3f} "
            f"{r['unfinished_det']:.1e}/{r['unfinished_sto']:.1e}        {r['entries']:<8d} {r['seconds']:.1f}",
            flush=True,
        )
    OUT.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(OUT, json.dumps(rows, indent=2))
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
