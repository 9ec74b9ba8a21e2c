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

    python benchmarks/ch4_optimality_bound.py [--horizon 20] [--n-f 1 2 3 5 7 10 13]

Writes ``benchmarks/results/ch4_optimality_bound.json`` (atomically).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from hybridsa.domains.uav import make_uav_problem
from hybridsa.experiments.results import atomic_write_text
from hybridsa.planners.exact import ExactSolver
from hybridsa.planners.mdp_baselines import DeterministicHumanPolicy, StochasticHumanPolicy

OUT = Path(__file__).parent / "results" / "ch4_optimality_bound.json"


def chain_value(start, horizon: int, transitions, terminal) -> tuple[float, float]:
    """H-step value of a fixed policy by forward dynamic programming over an augmented state.

    Args:
        start: the augmented start state (its first entry is the environment state s).
        transitions: ``f(state) -> (reward, [(next_state, probability), ...])`` under the policy.
        terminal: (S,) bool, absorbing environment states (no reward, not "unfinished").

    Returns:
        ``(value, unfinished)``: expected H-step return and P(mission not done after H steps).
    """
    dist = {start: 1.0}
    value = 0.0
    for _ in range(horizon):
        nxt: dict = {}
        for state, p in dist.items():
            if terminal[state[0]]:
                continue
            r, outs = transitions(state)
            value += p * r
            for key, q in outs:
                nxt[key] = nxt.get(key, 0.0) + p * q
        dist = nxt
    return value, sum(p for state, p in dist.items() if not terminal[state[0]])


def deterministic_value(model, s0: int, x0: int, horizon: int) -> tuple[float, float]:
    """H-step ``(value, unfinished)`` of Feng's deterministic-human policy in the true world ``model``."""
    pol = DeterministicHumanPolicy(model)
    n, human, T, R = pol.n, pol.human, model.T, model.R

    def step(state):  # state: (s, x, human tasks so far)
        s, x, c = state
        a = int(pol.policy[s, min(c, n)])
        c2 = c + (a == human)
        return R[s, x, a], [((int(s2), int(x2), c2), T[s, x, a, s2, x2]) for s2, x2 in zip(*np.nonzero(T[s, x, a]))]

    return chain_value((s0, x0, 0), horizon, step, model.terminal)


def stochastic_value(model, s0: int, x0: int, horizon: int) -> tuple[float, float]:
    """H-step ``(value, unfinished)`` of the stochastic-human MDP policy (profile sampled from eq. 2)."""
    pol = StochasticHumanPolicy(model)
    T, R, dyn = model.T, model.R, pol.profile_dyn

    def step(state):  # state: (s, true x, the policy's sampled x)
        s, x, y = state
        a = int(pol.policy[s, y])
        return R[s, x, a], [
            ((int(s2), int(x2), int(y2)), T[s, x, a, s2, x2] * dyn[s, y, a, y2])
            for s2, x2 in zip(*np.nonzero(T[s, x, a]))
            for y2 in np.flatnonzero(dyn[s, y, a])
        ]

    return chain_value((s0, x0, pol.start), horizon, step, model.terminal)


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
