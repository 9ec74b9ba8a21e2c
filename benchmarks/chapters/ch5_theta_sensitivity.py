"""How much does an error in θ cost on Grid5 and SeaGrid? (Ch.5: why particles keep up with HP² here.)

The seed explains BAMCP-G/PF's SeaGrid failures by "a slight deviation from the true parameter
values would result in significantly different transition probabilities".  This measures that
sensitivity on our domains, without search noise:

for θ ~ U[0, 1]^2 (``--worlds`` of them, seeded) and an error δ, θ̂ = θ + δ u (u a random unit
direction, clipped to the box); π_θ̂ is the optimal stationary policy of the MDP at θ̂ (value
iteration); its loss is ``V_θ^{π_θ}(s0) - V_θ^{π_θ̂}(s0)``, both evaluated at the true θ over the
domain's step limit (a policy that does not reach the goal in time is counted as a failure).

A planner whose posterior is off by δ in θ loses at most about this much per episode from the
error (it plans with a distribution near θ̂, not with θ̂ alone, and re-plans every step, so it
is typically less).  Compare with the particle error that ``benchmarks/chapters/ch5_beliefs.py`` measures
(0.02-0.04 for a few hundred particles) and with the 95 % half-width of a 100-run comparison.

    python benchmarks/chapters/ch5_theta_sensitivity.py [--worlds 40] [--deltas 0 0.02 0.05 0.1 0.2 0.3]

Writes ``benchmarks/results/ch5_theta_sensitivity.json`` (atomically).
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from hybridsa.domains.grid5 import make_grid5_problem
from hybridsa.domains.seagrid import make_seagrid_problem
from hybridsa.experiments.repo import BENCHMARK_RESULTS
from hybridsa.experiments.results import atomic_write_text
from hybridsa.planners.solvers.value_iteration import value_iteration

OUT = BENCHMARK_RESULTS / "ch5_theta_sensitivity.json"


def evaluate(mdp, policy: np.ndarray, s0: int, steps: int) -> tuple[float, float]:
    """``(value, P(not at a terminal after steps))`` of a stationary policy over ``steps`` steps.

    Args:
        mdp: a TabularMDP (T (S, A, S), R (S, A), terminal (S,)).
        policy: shape (S,), an action per state.
    """
    S = mdp.T.shape[0]
    idx = np.arange(S)
    T, R = mdp.T[idx, policy], np.where(mdp.terminal, 0.0, mdp.R[idx, policy])
    dist, value = np.zeros(S), 0.0
    dist[s0] = 1.0
    for _ in range(steps):
        value += dist @ R
        dist = dist @ T
        dist[mdp.terminal] = 0.0  # absorbed: no more cost, and not "unfinished"
    return float(value), float(dist.sum())


def losses(problem, thetas: np.ndarray, deltas, rng: np.random.Generator) -> list[dict]:
    """Mean and max loss (and failure rate) of planning with θ + δ u instead of θ, per δ."""
    model, s0, steps = problem.model, problem.initial_state, problem.max_steps
    best = {}
    for k, th in enumerate(thetas):
        mdp = model.mdp_at(th)
        best[k] = (mdp, evaluate(mdp, value_iteration(mdp).policy, s0, steps)[0])
    rows = []
    for delta in deltas:
        loss, fail = [], []
        for k, th in enumerate(thetas):
            u = rng.normal(size=th.shape)
            th_hat = np.clip(th + delta * u / np.linalg.norm(u), 0.0, 1.0)
            mdp, v_best = best[k]
            v, left = evaluate(mdp, value_iteration(model.mdp_at(th_hat)).policy, s0, steps)
            loss.append(v_best - v)
            fail.append(left)
        rows.append(
            {
                "domain": problem.name,
                "delta": float(delta),
                "mean_loss": float(np.mean(loss)),
                "max_loss": float(np.max(loss)),
                "mean_unfinished": float(np.mean(fail)),
                "worlds": len(thetas),
            }
        )
    return rows


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--worlds", type=int, default=40)
    ap.add_argument("--deltas", type=float, nargs="+", default=[0.0, 0.02, 0.05, 0.1, 0.2, 0.3])
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    thetas = rng.random((args.worlds, 2))
    rows = []
    print("domain   delta  mean loss  max loss  P(unfinished)")
    for problem in (make_grid5_problem(), make_seagrid_problem()):
        for r in losses(problem, thetas, args.deltas, rng):
            rows.append(r)
            print(
                f"{r['domain']:<8s} {r['delta']:<6.2f} {r['mean_loss']:<10.3f} {r['max_loss']:<9.3f} "
                f"{r['mean_unfinished']:.3f}",
                flush=True,
            )
    OUT.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(OUT, json.dumps(rows, indent=2))
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
