"""Belief errors against the uncapped exact posterior on SeaGrid (issue #17): reductions and particles.

For ``--histories`` θ ~ U[0, 1]² (seeded), an observation history is simulated at the true θ:
the clairvoyant policy's episode (until the goal or 75 steps; ``--stress`` instead restarts at
the start after each goal so every history has 75 transitions, as a long run would).  Along the
same history every belief below is updated and compared with the **uncapped** exact
PolynomialBelief (:func:`hybridsa.beliefs.belief_error.errors_along`):

* ``nnls_cap12``  -- today's default: NNLS projection whenever a degree passes 12;
* ``ols_cap12``   -- the seed's OLS projection (eq. 5.6), same trigger;
* ``ols_every5``  -- the seed's schedule: OLS every 5 updates down to degree 12;
* ``nnls_every5`` -- the same schedule with NNLS;
* ``g100`` / ``pf100_var`` / ``pf100_std`` -- BAMCP-G (M = 100, fixed draws) and BAMCP-PF
  (jitter 0.01 read as a variance / as a deviation): mean error only.

Reported per belief: mean over histories of the final ``mean_error``, ``tv`` and ``kl`` (and the
max), and the final degree.

    python benchmarks/chapters/ch5_reduction_error.py [--field gyre] [--histories 10] [--stress]
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np

from hybridsa.beliefs.belief_error import errors_along
from hybridsa.beliefs.polynomial import PolynomialBelief
from hybridsa.domains.seagrid import make_seagrid_field_problem
from hybridsa.experiments.repo import BENCHMARK_RESULTS
from hybridsa.experiments.results import atomic_write_text
from hybridsa.planners.baselines.theta_baselines import optimal_table

OUT = BENCHMARK_RESULTS / "ch5_reduction_error.json"


def history(problem, theta, rng, stress: bool) -> list[tuple[int, int, int]]:
    """``(s, a, s2)`` of the clairvoyant policy at ``theta`` (restarting after the goal if stress)."""
    m, H, s0 = problem.model, problem.max_steps, problem.initial_state
    tab = optimal_table(m, theta, H)
    out, s, t = [], s0, 0
    for _ in range(H):
        a = int(tab[H - 1 - t, s])
        probs = m.outcome_probs(s, a, theta)
        keys, p = list(probs), np.maximum(np.fromiter(probs.values(), float), 0.0)
        s2 = keys[rng.choice(len(keys), p=p / p.sum())]
        out.append((s, a, s2))
        s, t = s2, t + 1
        if m.is_terminal(s):
            if not stress:
                break
            s, t = s0, 0
    return out


def beliefs(model, seed: int) -> dict:
    lik, groups = model.likelihood, model.groups

    def poly(**kw):
        return PolynomialBelief(model.domain, model.dim, likelihood=lik, groups=groups, **kw)

    return {
        "nnls_cap12": poly(degree_cap=12, reduce_method="positive"),
        "ols_cap12": poly(degree_cap=12, reduce_method="ols"),
        "ols_every5": poly(reduce_every=5, reduce_to=12, reduce_method="ols"),
        "nnls_every5": poly(reduce_every=5, reduce_to=12, reduce_method="positive"),
        "g100": model.particle_belief("weighted", 100, seed=seed, on_deprivation="keep"),
        "pf100_var": model.particle_belief(
            "filter", 100, seed=seed, jitter=0.01, jitter_scale="var", on_deprivation="keep"
        ),
        "pf100_std": model.particle_belief(
            "filter", 100, seed=seed, jitter=0.01, jitter_scale="std", on_deprivation="keep"
        ),
    }


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--field", default="gyre")
    ap.add_argument("--histories", type=int, default=10)
    ap.add_argument("--stress", action="store_true")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    problem = make_seagrid_field_problem(args.field, degree_cap=None)
    rng = np.random.default_rng(args.seed)
    finals: dict[str, list[dict]] = {}
    lengths = []
    t0 = time.perf_counter()
    for h in range(args.histories):
        theta = rng.random(2)
        hist = history(problem, theta, rng, args.stress)
        lengths.append(len(hist))
        exact = PolynomialBelief(
            problem.model.domain, problem.model.dim, likelihood=problem.model.likelihood, groups=problem.model.groups
        )
        for name, b in beliefs(problem.model, seed=1000 * args.seed + h).items():
            rows = errors_along(hist, b, exact, every=len(hist))
            finals.setdefault(name, []).append(rows[-1])
    summary = {}
    print(
        f"SeaGrid {args.field}: {args.histories} histories, lengths {min(lengths)}-{max(lengths)} "
        f"(mean {np.mean(lengths):.1f}){' [stress: restarts]' if args.stress else ''}, "
        f"{time.perf_counter() - t0:.0f} s"
    )
    print("belief        mean|Δmean|  max|Δmean|   mean TV    max TV     mean KL    final degree")
    for name, rows in finals.items():
        me = np.array([r["mean_error"] for r in rows])
        tv = np.array([r["tv"] for r in rows])
        kl = np.array([r["kl"] for r in rows])
        deg = rows[-1]["degree"]
        summary[name] = {
            "mean_error": float(me.mean()),
            "max_mean_error": float(me.max()),
            "tv": float(np.nanmean(tv)) if np.isfinite(tv).any() else math.nan,
            "max_tv": float(np.nanmax(tv)) if np.isfinite(tv).any() else math.nan,
            "kl": float(np.nanmean(kl)) if np.isfinite(kl).any() else math.nan,
            "last_degree": list(deg) if isinstance(deg, tuple) else deg,
        }
        s = summary[name]
        print(
            f"{name:<13s} {s['mean_error']:<12.2e} {s['max_mean_error']:<12.2e} {s['tv']:<10.2e} "
            f"{s['max_tv']:<10.2e} {s['kl']:<10.2e} {s['last_degree']}"
        )
    OUT.parent.mkdir(parents=True, exist_ok=True)
    key = f"{args.field}{'_stress' if args.stress else ''}"
    old = json.loads(OUT.read_text()) if OUT.exists() else {}
    old[key] = {"settings": vars(args), "lengths": lengths, "beliefs": summary}
    atomic_write_text(OUT, json.dumps(old, indent=2))
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
