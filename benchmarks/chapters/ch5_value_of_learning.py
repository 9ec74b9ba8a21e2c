"""Value of learning θ per Ch.5 domain: θ-blind vs clairvoyant, exact (issue #17).

For ``--worlds`` θ drawn from the prior (the problem's ``sample_hidden``, seeded), each policy is
evaluated exactly at the true θ over the episode's step limit (no simulation noise; a run that
times out pays every step, a grounding pays ``failure_cost``):

* ``clairvoyant``: the optimal time-indexed policy at the true θ (finite-horizon DP);
* ``prior_mean``: the optimal policy at the prior-mean θ (θ-blind, what plugging in the mean does);
* ``blind_plugin``: the best plug-in policy π_θ' (optimal at a fixed θ' of a small grid) on
  ``--train`` *other* prior draws;
* ``blind_stationary``: the best θ-independent stationary policy found by local search on those
  draws (costs of both are upper bounds on the best blind cost; see
  :mod:`hybridsa.planners.baselines.theta_baselines`);
* ``north`` (SeaGrid only): "always north".

The computation is :func:`hybridsa.planners.baselines.theta_baselines.value_of_learning`.

Printed per domain: mean cost ± s.e. over the worlds, failure rate, and the value of learning
``(cost_blind - cost_clairvoyant) / cost_clairvoyant`` for each blind policy, with the s.e. of
the paired difference.  The value is first in each block, as the issue asks.

    python benchmarks/chapters/ch5_value_of_learning.py [--worlds 200] [--train 64] [--domains seagrid_gyre ...]

Writes ``benchmarks/results/ch5_value_of_learning.json`` (atomically; domains not run keep their entries).
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from hybridsa.domains.grid5 import make_grid5_hard_problem, make_grid5_problem
from hybridsa.domains.sa_mixture import make_sa_simplex_problem
from hybridsa.domains.seagrid import make_seagrid_field_problem
from hybridsa.domains.skill_chain import make_skill_chain_problem
from hybridsa.domains.weather import make_weather_problem
from hybridsa.experiments.repo import BENCHMARK_RESULTS
from hybridsa.experiments.results import atomic_write_text
from hybridsa.planners.baselines.theta_baselines import value_of_learning

OUT = BENCHMARK_RESULTS / "ch5_value_of_learning.json"


def _domains():
    return {
        "seagrid_gyre": lambda: make_seagrid_field_problem("gyre"),
        "seagrid_strait": lambda: make_seagrid_field_problem("strait"),
        "seagrid_ripple": lambda: make_seagrid_field_problem("ripple"),
        "grid5": make_grid5_problem,
        "grid5_hard": make_grid5_hard_problem,
        "weather": make_weather_problem,
        "sa_simplex": make_sa_simplex_problem,
        **{f"skill_chain_n{n}": (lambda n=n: make_skill_chain_problem(num_params=n)) for n in range(1, 7)},
    }


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--worlds", type=int, default=200)
    ap.add_argument("--train", type=int, default=64, help="prior draws for the stationary blind search (0: skip)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--domains", nargs="+", default=None)
    args = ap.parse_args(argv)
    doms = _domains()
    names = args.domains or list(doms)
    bad = [n for n in names if n not in doms]
    if bad:
        raise SystemExit(f"unknown domain(s) {bad}; known: {sorted(doms)}")
    OUT.parent.mkdir(parents=True, exist_ok=True)
    for name in names:
        t0 = time.perf_counter()
        problem = doms[name]()
        r = value_of_learning(problem, args.worlds, args.train, np.random.default_rng(args.seed))
        r["seed"] = args.seed
        print(f"== {name}  ({args.worlds} worlds, {time.perf_counter() - t0:.0f} s); best blind: {r['best_blind']}")
        for k, v in r["value_of_learning"].items():
            print(f"   value of learning θ vs {k:<16s} {100 * v['ratio']:6.1f} % ± {100 * v['se']:.1f}")
        for k, v in r["policies"].items():
            print(f"   {k:<18s} cost {v['cost']:7.2f} ± {v['se']:.2f}   P(fail) {v['fail']:.3f}")
        # Written after every domain, merged: other domains keep their earlier results.
        old = json.loads(OUT.read_text()) if OUT.exists() else {}
        atomic_write_text(OUT, json.dumps(old | {name: r}, indent=2))
        print(f"   wrote {OUT.name}[{name!r}]", flush=True)


if __name__ == "__main__":
    main()
