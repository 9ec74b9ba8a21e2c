"""Ch.5 belief accuracy and cost on real trajectories: exact HP² vs BAMCP-G / -PF particles.

For each domain, draws ``runs`` true θ ~ U[0,1]^N, walks ``steps`` real steps with a fixed
exploring policy (cycling the actions), updates every belief along the same trajectory and
reports, per belief: the error of the posterior mean against the **uncapped** exact posterior
(RMS over runs), the effective sample size left, and the seconds per update.  This separates how
well each belief tracks θ from how well the search uses it.

The reference is the exact posterior with no degree cap.  The planners' HP² belief is the one the
domain configures: on SeaGrid it is capped at degree 12 (non-negative degree reduction past the
cap), so its own error is measured too; on Grid5 and the skill chain there is no cap and the HP²
belief *is* the reference (error 0 by construction).

    python benchmarks/chapters/ch5_beliefs.py [--runs 20] [--steps 30] [--json PATH]
"""

from __future__ import annotations

import argparse
import json
import random
import time

import numpy as np

from hybridsa.domains.grid5 import make_grid5_problem
from hybridsa.domains.seagrid import make_seagrid_problem
from hybridsa.domains.skill_chain import make_skill_chain_problem
from hybridsa.models.hppmdp import particle_belief


def trajectory(problem, theta, steps, rng):
    m, s, out = problem.model, problem.initial_state, []
    for t in range(steps):
        if m.is_terminal(s):
            s = problem.initial_state
        acts = m.actions(s)
        a = acts[t % len(acts)]
        s2 = m.step(s, theta, a, rng)[0]
        out.append((s, a, s2))
        s = s2
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--steps", type=int, default=30)
    ap.add_argument("--json", default=None, help="also write the rows to this JSON file")
    args = ap.parse_args()
    # (name, factory of the configured problem, factory of the uncapped reference, particle sizes)
    domains = [
        ("grid5", make_grid5_problem, lambda: make_grid5_problem(degree_cap=None), (10, 100, 500)),
        ("seagrid", make_seagrid_problem, lambda: make_seagrid_problem(degree_cap=None), (100, 300, 500)),
        (
            "skill_chain N=6",
            lambda: make_skill_chain_problem(6),
            lambda: make_skill_chain_problem(6, degree_cap=None),
            (10, 100, 1000),
        ),
    ]
    rows = []
    print("| domain | belief | M | RMS error of posterior mean vs uncapped exact | mean ESS | ms / update |")
    print("|---|---|---|---|---|---|")
    for name, mk, mk_ref, ms in domains:
        p, ref_prior = mk(), mk_ref().prior
        np_rng, rng = np.random.default_rng(0), random.Random(0)
        stats: dict = {}
        for run in range(args.runs):
            theta = np_rng.random(p.model.dim).tolist()
            traj = trajectory(p, theta, args.steps, rng)
            exact = ref_prior  # uncapped: the error reference
            for tr in traj:
                exact = exact.update(*tr)
            hp2, t0 = p.prior, time.perf_counter()  # as configured (capped on SeaGrid)
            for tr in traj:
                hp2 = hp2.update(*tr)
            dt = (time.perf_counter() - t0) / len(traj)
            stats.setdefault(("exact", None), []).append((float(np.sum((hp2.mean() - exact.mean()) ** 2)), np.nan, dt))
            for kind in ("weighted", "filter"):
                for m in ms:
                    b, t0 = particle_belief(p, kind, m, seed=run, on_deprivation="reinvigorate"), time.perf_counter()
                    for tr in traj:
                        b = b.update(*tr)
                    dt = (time.perf_counter() - t0) / len(traj)
                    err = float(np.sum((b.mean() - exact.mean()) ** 2))
                    stats.setdefault((kind, m), []).append((err, b.ess, dt))
        for (kind, m), vals in stats.items():
            v = np.array(vals, dtype=float)
            label = {"exact": "HP² exact", "weighted": "BAMCP-G", "filter": "BAMCP-PF"}[kind]
            ess = "—" if kind == "exact" else f"{np.nanmean(v[:, 1]):.1f}"
            rms, ms_upd = float(np.sqrt(v[:, 0].mean())), float(1e3 * v[:, 2].mean())
            print(f"| {name} | {label} | {m or '—'} | {rms:.4f} | {ess} | {ms_upd:.3f} |")
            rows.append(
                {
                    "domain": name,
                    "belief": label,
                    "M": m,
                    "rms_error_vs_uncapped": rms,
                    "mean_ess": None if kind == "exact" else float(np.nanmean(v[:, 1])),
                    "ms_per_update": ms_upd,
                }
            )
    if args.json:
        with open(args.json, "w") as f:
            json.dump(
                {
                    "command": f"python benchmarks/chapters/ch5_beliefs.py --runs {args.runs} --steps {args.steps}",
                    "reference": "exact posterior with no degree cap",
                    "rows": rows,
                },
                f,
                indent=1,
            )


if __name__ == "__main__":
    main()
