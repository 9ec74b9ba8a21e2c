"""Ch.5 belief accuracy and cost on real trajectories: exact HP² vs BAMCP-G / -PF particles.

For each domain, draws ``runs`` true θ ~ U[0,1]^N, walks ``steps`` real steps with a fixed
exploring policy (cycling the actions), updates every belief along the same trajectory and
reports, per belief: the error of the posterior mean against the exact one (RMS over runs),
the effective sample size left, and the seconds per update.  This separates how well each
belief tracks θ from how well the search uses it.

    python benchmarks/ch5_beliefs.py [--runs 20] [--steps 30]
"""

from __future__ import annotations

import argparse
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
    args = ap.parse_args()
    domains = [("grid5", make_grid5_problem, (10, 100, 500)), ("seagrid", make_seagrid_problem, (100, 300, 500)),
               ("skill_chain N=6", lambda: make_skill_chain_problem(6), (10, 100, 1000))]
    print("| domain | belief | M | RMS error of posterior mean vs exact | mean ESS | ms / update |")
    print("|---|---|---|---|---|---|")
    for name, mk, ms in domains:
        p = mk()
        np_rng, rng = np.random.default_rng(0), random.Random(0)
        stats: dict = {}
        for run in range(args.runs):
            theta = np_rng.random(p.model.dim).tolist()
            traj = trajectory(p, theta, args.steps, rng)
            exact, t0 = p.prior, time.perf_counter()
            for tr in traj:
                exact = exact.update(*tr)
            stats.setdefault(("exact", None), []).append((0.0, np.nan, (time.perf_counter() - t0) / len(traj)))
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
            print(f"| {name} | {label} | {m or '—'} | {np.sqrt(v[:, 0].mean()):.4f} | {ess} | {1e3 * v[:, 2].mean():.3f} |")


if __name__ == "__main__":
    main()
