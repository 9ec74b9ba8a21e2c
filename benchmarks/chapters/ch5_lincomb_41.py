"""Seed Ch.4 §4.1's limitation, measured: SO-SAS belief collapse vs the simplex HP²-MDP posterior.

The true human is ``0.625 MC_1 + 0.375 MC_2`` (fails a task with 0.4; MC_1: 0.1, MC_2: 0.9;
:mod:`hybridsa.domains.sa_mixture`).  Two models of it, both with a uniform prior:

* SO-SAS: the human *is* MC_1 or MC_2 (categorical belief);
* simplex HP²-MDP: the human is ``θ_1 MC_1 + θ_2 MC_2`` (Bernstein belief on the 1-simplex).

Part 1 (exact, no sampling): after n human attempts with k ~ Binomial(n, 0.4) failures, the
expected SO-SAS belief in MC_1 and the probability that it has collapsed (max(B) > 0.99), and the
simplex posterior's mean θ_1, its expected error |E[θ_1] - 0.625| and its s.d.

Part 2 (exact): the Bayes-optimal policy of each model (finite-horizon DP over its belief tree,
``--tasks`` tasks, 3 decisions per task) evaluated in the *true* world: expected cost, against
the clairvoyant (optimal at the true θ) and θ-blind (optimal at the prior mean) policies.

    python benchmarks/chapters/ch5_lincomb_41.py [--tasks 6] [--robot-cost 2.0] [--fail-penalty 2.0]
"""

from __future__ import annotations

import argparse
import json
import math

import numpy as np

from hybridsa.domains.sa_mixture import H_FAIL, H_OK, HUMAN, LINCOMB_TRUE, READY, lincomb_sosas, make_lincomb_problem
from hybridsa.experiments.repo import BENCHMARK_RESULTS
from hybridsa.experiments.results import atomic_write_text
from hybridsa.planners.baselines.theta_baselines import evaluate_policy, optimal_table
from hybridsa.planners.solvers.exact import ExactSolver

OUT = BENCHMARK_RESULTS / "ch5_lincomb_41.json"


def collapse_table(ns=(1, 2, 5, 10, 20, 50, 100)) -> list[dict]:
    """Part 1: exact expectations over k ~ Binomial(n, p_true) failures in n human attempts."""
    prob = make_lincomb_problem(num_tasks=1)
    sosas = lincomb_sosas(num_tasks=1)
    p_true = LINCOMB_TRUE[0] * 0.1 + LINCOMB_TRUE[1] * 0.9
    s0, ok, fail = 0, 4 * 1 + H_OK, H_FAIL  # a success finishes the single task; a failure stays
    rows = []
    for n in ns:
        e_b1 = p_coll = e_mean = e_err = e_sd = 0.0
        for k in range(n + 1):
            w = math.comb(n, k) * p_true**k * (1 - p_true) ** (n - k)
            # Order does not matter for static θ: condition on k failures then n - k successes.
            b, c = prob.prior, sosas.prior_belief()
            for i in range(n):
                s2 = fail if i < k else ok
                b, c = b.update(s0, HUMAN, s2), c.update(s0, HUMAN, s2)
            p1 = float(c.mean()[0]) if c.mean().shape == (2,) else float(c.probs[0])
            m = float(b.mean()[0])
            e_b1 += w * p1
            p_coll += w * (max(p1, 1 - p1) > 0.99)
            e_mean += w * m
            e_err += w * abs(m - LINCOMB_TRUE[0])
            e_sd += w * math.sqrt(float(b.var()[0]))
        rows.append(
            {
                "n": n,
                "sosas_E_B_MC1": e_b1,
                "sosas_P_collapsed": p_coll,
                "simplex_E_mean_theta1": e_mean,
                "simplex_E_abs_error": e_err,
                "simplex_E_sd": e_sd,
            }
        )
    return rows


def true_cost(model, belief0, s0, horizon: int, truth, max_entries: int = 2_000_000) -> float:
    """Expected cost in the true world of ``model``'s Bayes-optimal policy (ties: first action)."""
    solver = ExactSolver(model, s0, belief0, horizon, max_entries=max_entries)
    memo: dict = {}

    def value(s, b, togo):
        if togo == 0 or truth.is_terminal(s):
            return 0.0
        key = (s, b.key(), togo)
        if key not in memo:
            q = solver.q_values(s, b, togo)
            a = int(np.argmax(np.where(np.isfinite(q), q, -np.inf)))
            v = 0.0
            for s2, p in truth.outcome_probs(s, a, LINCOMB_TRUE).items():
                if p > 0:
                    r = truth.R[s, a] + truth.outcome_rewards.get((s, a, s2), 0.0)
                    v += p * (r + value(s2, b.update(s, a, s2), togo - 1))
            memo[key] = v
        return memo[key]

    return -value(s0, belief0, horizon)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tasks", type=int, default=6)
    ap.add_argument("--robot-cost", type=float, nargs="+", default=[2.0, 2.5, 2.9, 3.2, 4.0])
    ap.add_argument("--fail-penalty", type=float, default=2.0)
    args = ap.parse_args(argv)
    out = {"collapse": collapse_table()}
    print("n   SO-SAS E[B(MC1)]  P(collapsed)   simplex E[mean θ1]  E|err|   E[sd]")
    for r in out["collapse"]:
        print(
            f"{r['n']:<4d}{r['sosas_E_B_MC1']:<18.3f}{r['sosas_P_collapsed']:<15.3f}{r['simplex_E_mean_theta1']:<20.3f}"
            f"{r['simplex_E_abs_error']:<9.3f}{r['simplex_E_sd']:.3f}"
        )
    out["costs"] = []
    print(
        f"\nexpected cost in the true world ({args.tasks} tasks, fail penalty {args.fail_penalty}; "
        "true human: robot is better iff robot cost < 3.0):"
    )
    print("robot cost  SO-SAS B-opt  simplex B-opt  clairvoyant  θ-blind(prior mean)")
    for rc in args.robot_cost:
        prob = make_lincomb_problem(args.tasks, rc, args.fail_penalty)
        sosas = lincomb_sosas(args.tasks, rc, args.fail_penalty)
        H, s0, truth = prob.max_steps, prob.initial_state, prob.model
        assert s0 == READY
        costs = {
            "robot_cost": rc,
            "horizon": H,
            "sosas_bayes_optimal": true_cost(sosas, sosas.prior_belief(), s0, H, truth),
            "simplex_bayes_optimal": true_cost(truth, prob.prior, s0, H, truth),
        }
        mdp = truth.mdp_at(LINCOMB_TRUE)
        for name, th in (("clairvoyant", LINCOMB_TRUE), ("theta_blind_prior_mean", prob.prior.mean())):
            costs[name] = -evaluate_policy(mdp, optimal_table(truth, th, H), s0, H)["return"]
        out["costs"].append(costs)
        print(
            f"{rc:<12.2f}{costs['sosas_bayes_optimal']:<14.3f}{costs['simplex_bayes_optimal']:<15.3f}"
            f"{costs['clairvoyant']:<13.3f}{costs['theta_blind_prior_mean']:.3f}"
        )
    out["settings"] = vars(args)
    OUT.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(OUT, json.dumps(out, indent=2))
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
