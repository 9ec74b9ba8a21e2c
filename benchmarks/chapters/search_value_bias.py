"""How far guided search's root value (the self-play value target) is from exact V* on the beliefs it visits.

    python benchmarks/chapters/search_value_bias.py CHECKPOINT [--max-steps 40] [--episodes 20] [--budget 100]

Plays self-play episodes of Tiger (``domain.factory.max_steps``) with the checkpoint's net and its training
search settings, looks every visited (steps to go, state, belief) up in the exact belief tree and prints the
mean and RMSE of ``root value - V*`` and of ``return that followed - V*``. Why exact_weight < 1 raises the
value error on Tiger-40 (docs/learned/tiger40_policy_iteration.md).
"""

from __future__ import annotations

import argparse

import numpy as np

from hybridsa.domains.tiger import make_tiger_problem
from hybridsa.learn.checkpoint import load_checkpoint
from hybridsa.learn.selfplay import play_episodes
from hybridsa.planners.solvers.exact import ExactSolver


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("checkpoint")
    ap.add_argument("--max-steps", type=int, default=40)
    ap.add_argument("--episodes", type=int, default=20)
    ap.add_argument("--budget", type=int, default=100)
    a = ap.parse_args()
    pl = load_checkpoint(a.checkpoint)
    tc = pl["config"]["trainer"]
    H = a.max_steps
    job = {
        "domain_factory": {"_target_": "hybridsa.domains.tiger.make_tiger_problem", "max_steps": H},
        "settings": {k: v for k, v in tc["search"].items() if k != "seed"},
        "payload": {"meta": pl["meta"], "net": pl["net"]},
        "feature_spec": pl["meta"]["features"],
        "budget": a.budget,
        "prior_mix": tc["prior_mix"],
        "backend": tc["backend"],
        "seeds": [(1000 + k, 2000 + k) for k in range(a.episodes)],
    }
    res = play_episodes(job)
    p = make_tiger_problem(max_steps=H)
    sol = ExactSolver(p.model, p.initial_state, p.prior, H)
    root, ret = [], []
    for r in res["rows"]:
        togo, s, key = r["key"]
        j = sol.layers[H - togo].get((s, key))
        if j is not None:
            v = sol.nodes[H - togo][j].value
            root.append(r["root_value"] - v)
            ret.append(r["return_to_go"] - v)
    root, ret = np.array(root), np.array(ret)
    print(f"{len(root)} decisions of {a.episodes} episodes at {a.budget} simulations:")
    print(f"  root value - V*: mean {root.mean():.2f}, RMSE {np.sqrt((root**2).mean()):.2f}")
    print(f"  return that followed - V*: mean {ret.mean():.2f}, RMSE {np.sqrt((ret**2).mean()):.2f}")


if __name__ == "__main__":
    main()
