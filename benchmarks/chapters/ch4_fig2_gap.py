"""Does POMCP find the saving the exact bound allows at n_f = 2 (seed Ch.4 Fig. 2)? The gap against the budget.

At n_f = 2 the exact solver says a Bayes-optimal SO-SAS planner saves V* − V_det = 2.66 petrol over
Feng's deterministic-human MDP within 20 decisions (benchmarks/chapters/ch4_optimality_bound.py), but POMCP at
10^4 simulations did not show it (+0.01 [−1.76, +1.78] over 2000 runs).  Returns are too noisy to see
a gap of 2.66 (their s.d. is ~40), so this measures POMCP's regret directly, with the exact Q-values.

The problem is the UAV SO-SAS at n_f = 2 truncated to H = 20 decisions (the mission is over by then
with probability ≥ 0.999).  For every decision POMCP takes, at belief b_t with h = H − t steps to go,
the exact solver gives Q*_h(b_t, ·), and the decision's *action gap* is ``max Q* − Q*(b_t, a_t)``.
By the performance-difference identity over the belief MDP, the expected sum of the gaps along
POMCP's own trajectories is exactly ``V* − V_POMCP``.  So

    saving over Feng's MDP = (V* − V_det) − E[Σ_t gap_t],

and the fraction of the possible saving POMCP finds is ``1 − E[Σ gap] / (V* − V_det)``.  The gaps are
0 at most decisions, so this estimator needs far fewer episodes than a paired return difference; both
are reported (the returns paired with the deterministic MDP on the same seeds).

    python benchmarks/chapters/ch4_fig2_gap.py [--budgets 1000 10000 100000 300000 1000000] [--episodes 200 ...]
                                      [--n-f 2] [--exploration 60] [--backend compiled]

``--episodes`` takes one count, or one per budget.  Writes ``benchmarks/results/ch4_fig2_gap.json``
atomically (one row per budget) and prints a table.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from hybridsa.domains.uav import make_uav_problem
from hybridsa.experiments.equivalence import t_interval
from hybridsa.experiments.mdp_baseline_values import deterministic_value  # Feng's policy, exact H-step value
from hybridsa.experiments.repo import BENCHMARK_RESULTS
from hybridsa.experiments.results import atomic_write_text
from hybridsa.planners.baselines.mdp_baselines import DeterministicHumanPolicy
from hybridsa.planners.baselines.policies import PolicyPlanner
from hybridsa.planners.make import mcts
from hybridsa.planners.search.mcts import MCTSSettings
from hybridsa.planners.solvers.exact import ExactSolver
from hybridsa.runs.episodes import run_episode
from hybridsa.types import truncate_problem

OUT = BENCHMARK_RESULTS / "ch4_fig2_gap.json"


def interval(x: np.ndarray) -> tuple[float, float, float]:
    """Mean and 95 % t-interval of ``x`` (n,)."""
    return t_interval(x)


def gap_episodes(problem, solver: ExactSolver, planner, budget, seeds) -> tuple[np.ndarray, np.ndarray, int]:
    """Per episode: the sum of exact action gaps (n,), the return (n,), and the decisions off the exact tree."""
    gaps, rets, missing = [], [], 0

    def on_decision(s, belief, steps_left, res, reward):
        nonlocal total, missing
        try:
            q = solver.q_values(s, belief, steps_left)
        except KeyError:  # cannot happen with the correct model; counted so it would show
            missing += 1
            return
        total += float(np.max(q) - q[res.action])

    for seed in seeds:
        total = 0.0
        ep = run_episode(problem, planner, budget, int(seed), on_decision=on_decision)
        gaps.append(total)
        rets.append(ep.ret)
    return np.asarray(gaps), np.asarray(rets), missing


def saving_points(rows: list[dict]) -> list[dict]:
    """The saving over Feng's MDP per budget as findings points ``{x: budget, mean, lo, hi, n}`` (docs/findings.yaml)."""
    return [
        {
            "x": r["budget"],
            "mean": r["saving_vs_det"][0],
            "lo": r["saving_vs_det"][1],
            "hi": r["saving_vs_det"][2],
            "n": r["episodes"],
        }
        for r in rows
    ]


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n-f", type=float, default=2.0)
    ap.add_argument("--horizon", type=int, default=20)
    ap.add_argument("--budgets", type=int, nargs="+", default=[1000, 10_000, 100_000, 300_000, 1_000_000])
    ap.add_argument("--episodes", type=int, nargs="+", default=[200])
    ap.add_argument("--exploration", type=float, default=60.0)
    ap.add_argument("--backend", default="compiled", choices=("compiled", "python", "auto"))
    ap.add_argument("--out", type=Path, default=OUT)
    args = ap.parse_args(argv)
    episodes = args.episodes * len(args.budgets) if len(args.episodes) == 1 else args.episodes
    if len(episodes) != len(args.budgets):
        ap.error(f"--episodes takes 1 or {len(args.budgets)} counts, got {len(episodes)}")

    command = "python benchmarks/chapters/ch4_fig2_gap.py " + " ".join(sys.argv[1:] if argv is None else argv)
    problem = truncate_problem(make_uav_problem(n_f_d=args.n_f), args.horizon)
    t0 = time.perf_counter()
    solver = ExactSolver(problem.model, problem.initial_state, problem.prior, args.horizon, max_entries=3_000_000)
    x0 = int(problem.sample_hidden(np.random.default_rng(0)))  # b0(alert) = 1: every world starts alert
    v_det, _ = deterministic_value(problem.model, problem.initial_state, x0, args.horizon)
    possible = solver.value - v_det  # exact: the most any planner can save over Feng's MDP
    det = PolicyPlanner(problem.model, DeterministicHumanPolicy(problem.model))
    n_max = max(episodes)
    det_gap, det_ret, _ = gap_episodes(problem, solver, det, None, range(n_max))
    print(
        f"exact solve: {solver.num_entries} entries, {time.perf_counter() - t0:.1f} s; V* = {solver.value:.3f}, "
        f"V_det = {v_det:.3f}, V* - V_det = {possible:.3f}; Feng's MDP's E[sum gap] estimated by the same "
        f"estimator over {n_max} episodes: {interval(det_gap)}",
        flush=True,
    )
    rows = []
    print(
        "budget    n    E[sum gap] (95%)          saving vs det (exact-gap)  found   paired return POMCP-det (95%)"
        "       s/episode",
        flush=True,
    )
    for budget, n in zip(args.budgets, episodes):
        settings = MCTSSettings(max_depth=args.horizon, exploration=args.exploration)
        planner = mcts(problem, seed=0, settings=settings, backend=args.backend)
        t1 = time.perf_counter()
        gaps, rets, missing = gap_episodes(problem, solver, planner, budget, range(n))
        secs = time.perf_counter() - t1
        g = interval(gaps)
        saving = (possible - g[0], possible - g[2], possible - g[1])
        d = interval(rets - det_ret[:n])
        row = {
            "n_f": args.n_f,
            "horizon": args.horizon,
            "budget": budget,
            "episodes": n,
            "exploration": args.exploration,
            "backend": args.backend,
            "V_star": solver.value,
            "V_det": v_det,
            "max_saving_vs_det": possible,
            "det_sum_gap_estimate": interval(det_gap[:n]),
            "pomcp_sum_gap": g,
            "saving_vs_det": saving,
            "found_fraction": 1.0 - g[0] / possible if possible > 0 else float("nan"),
            "paired_return_vs_det": d,
            "return": interval(rets),
            "off_tree_decisions": missing,
            "seconds": secs,
            "seconds_per_episode": secs / n,
        }
        rows.append(row)
        print(
            f"{budget:<9d} {n:<4d} {g[0]:6.3f} [{g[1]:6.3f}, {g[2]:6.3f}]   {saving[0]:+6.3f} [{saving[1]:+.3f}, "
            f"{saving[2]:+.3f}]  {row['found_fraction']:5.0%}   {d[0]:+6.2f} [{d[1]:+6.2f}, {d[2]:+6.2f}]"
            f"   {secs / n:8.2f}",
            flush=True,
        )
        args.out.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_text(
            args.out, json.dumps({"command": command, "rows": rows, "saving_points": saving_points(rows)}, indent=2)
        )
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
