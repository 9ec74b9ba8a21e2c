"""A/B of ``HPPMDP.step``: the current step vs evaluating every outcome polynomial at θ.

The baseline is the step before the constant-row fast path (every row, θ-free or not, evaluated
outcome by outcome from its monomial terms).  Both run in one process, alternating, on fresh
searches from each domain's start state; the median simulations/s of each and the ratio.

    python benchmarks/speed/hppmdp_step_ab.py nav_grid nav_fixed seq_3x10 grid5
"""

from __future__ import annotations

import statistics
import sys

from hybridsa.experiments.config import register_configs
from hybridsa.experiments.repo import load_problem
from hybridsa.models import hppmdp
from hybridsa.planners.make import mcts
from hybridsa.planners.search.mcts import MCTSSettings


def polynomial_step(self, s, theta, a, rng):
    """The baseline: evaluate each outcome's polynomial at θ until the cumulative passes u."""
    outs = self._fast[(s, a)][0]
    u, acc = rng.random(), 0.0
    for out, t in zip(outs, self._terms[(s, a)]):
        acc += hppmdp._eval_terms(t, theta)
        if u < acc:
            break
    s2, r, done = out
    return s2, theta, r, done, s2


def main(domains, reps: int = 9, sims: int = 1500) -> None:
    register_configs()
    current = hppmdp.HPPMDP.step
    for dom in domains:
        p = load_problem(dom)
        mcts(p, 0, MCTSSettings(max_depth=20, exploration=1.0), backend="python").plan(
            p.initial_state, p.prior, 300
        )  # warm caches
        speed = {"baseline": [], "current": []}
        try:
            for rep in range(reps):
                for name, fn in (("baseline", polynomial_step), ("current", current)):
                    hppmdp.HPPMDP.step = fn
                    r = mcts(p, rep, MCTSSettings(max_depth=20, exploration=1.0), backend="python").plan(
                        p.initial_state, p.prior, sims
                    )
                    speed[name].append(r.simulations / r.seconds)
        finally:
            hppmdp.HPPMDP.step = current
        b, c = statistics.median(speed["baseline"]), statistics.median(speed["current"])
        print(f"{dom}: baseline {b:.0f} sims/s, current {c:.0f} sims/s, ratio {c / b:.2f}")


if __name__ == "__main__":
    main(sys.argv[1:] or ["nav_grid", "nav_fixed", "seq_3x10", "grid5"])
