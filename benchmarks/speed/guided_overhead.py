"""What a guided decision costs over a pure one at the same simulations, per domain (issue #20, equal wall time).

    PYTHONPATH=. python benchmarks/speed/guided_overhead.py [--domains seq_3x10 sa_simplex uav_continuous_wide uav_continuous_wide6]
        [--sims 100] [--reps 200] [--episodes 0] [--out benchmarks/results/guided_overhead.json]

For each domain the planners of ``conf/experiment/hundredth_<domain>.yaml`` are built as the eval harness builds
them (guided: the frozen-belief net leaf with its committed net, ``results/learned/hundredth/<domain>_net.pt``; pure:
the same compiled engine with random rollouts, ``baselines.pure_same``), and one decision at the root is timed
``--reps`` times each, alternating guided and pure in one process after a warm-up.  A new planner is built every
``--per-planner`` decisions, as the harness builds one per episode, so the per-planner costs (the net's load and
checks, the table buffers) are in the figures.  Reported: the median milliseconds per decision of each and their
ratio; the difference is what guided search spends outside the kernel (the value and prior tables).

``--episodes N`` times whole episodes instead, as the eval harness runs them: for each of N seeds a planner per
row is built and runs one episode (guided and pure alternate seed by seed), and the figures are the mean time per
decision over all decisions.  Between two decisions of an episode the belief update and the other row's episode
run, so code and data are as cold as in an interleaved eval; a loop of decisions at one root (the default) keeps
them warm and shows about half of guided's extra cost.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
from hydra import compose, initialize_config_dir
from hydra.utils import instantiate

from hybridsa.experiments.config import register_configs
from hybridsa.experiments.repo import REPO_ROOT
from hybridsa.experiments.results import atomic_write_text
from hybridsa.runs.build_planner import build_planner
from hybridsa.types import Budget

ROOT = REPO_ROOT


def time_domain(domain: str, sims: int, reps: int, per_planner: int) -> dict:
    """Median ms per decision of guided and pure search at ``sims`` simulations on ``domain``'s root."""
    problem, arms = _arms(domain)
    times: dict = {k: [] for k in arms}
    planners: dict = {}
    for i in range(reps + per_planner):  # the first per_planner rounds warm up (numba cache, lowering)
        for name, pcfg in arms.items():
            if i % per_planner == 0:
                planners[name] = build_planner(pcfg, problem, seed=i)
                planners[name].reset()
            t = time.perf_counter()
            planners[name].plan(problem.initial_state, problem.prior, Budget.of(sims))
            if i >= per_planner:
                times[name].append(time.perf_counter() - t)
    g, p = (1e3 * float(np.median(times[k])) for k in ("guided", "pure"))
    return {
        "domain": domain,
        "sims": sims,
        "reps": reps,
        "guided_ms": g,
        "pure_ms": p,
        "ratio": g / p,
        "overhead_ms": g - p,
    }


def time_episodes(domain: str, sims: int, episodes: int) -> dict:
    """Mean ms per decision of guided and pure search at ``sims`` simulations over ``episodes`` interleaved episodes."""
    from hybridsa.runs.episodes import run_episode

    problem, arms = _arms(domain)
    per: dict = {k: [] for k in arms}
    for seed in range(episodes + 5):  # the first 5 seeds warm up
        for name, pcfg in arms.items():
            res = run_episode(problem, build_planner(pcfg, problem, seed=seed), Budget.of(sims), seed)
            if seed >= 5:
                per[name] += [res.mean_decision_seconds] * res.steps
    g, p = (1e3 * float(np.mean(per[k])) for k in ("guided", "pure"))
    return {
        "domain": domain,
        "sims": sims,
        "episodes": episodes,
        "guided_ms": g,
        "pure_ms": p,
        "ratio": g / p,
        "overhead_ms": g - p,
    }


def _arms(domain: str) -> tuple:
    """``(problem, {"guided": planner config, "pure": planner config})`` of ``hundredth_<domain>`` with its net."""
    net = ROOT / "results" / "learned" / "hundredth" / f"{domain}_net.pt"
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base=None):
        cfg = compose("eval", overrides=[f"experiment=hundredth_{domain}", f"checkpoint={net}"])
    return instantiate(cfg.domain.factory), {"guided": cfg.planner, "pure": cfg.baselines.pure_same}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--domains", nargs="+", default=["seq_3x10", "sa_simplex", "uav_continuous_wide", "uav_continuous_wide6"]
    )
    ap.add_argument("--sims", type=int, default=100)
    ap.add_argument("--reps", type=int, default=200)
    ap.add_argument("--per-planner", type=int, default=10, help="decisions per planner (an episode's worth)")
    ap.add_argument("--episodes", type=int, default=0, help="time this many interleaved episodes instead (0: a loop)")
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results" / "guided_overhead.json")
    args = ap.parse_args(argv)
    register_configs()
    rows = []
    for d in args.domains:
        r = (
            time_episodes(d, args.sims, args.episodes)
            if args.episodes
            else time_domain(d, args.sims, args.reps, args.per_planner)
        )
        rows.append(r)
        print(
            f"{d}: guided {r['guided_ms']:.2f} ms, pure {r['pure_ms']:.2f} ms per decision at {args.sims} "
            f"simulations: ratio {r['ratio']:.2f}, overhead {r['overhead_ms']:.2f} ms"
        )
    out = {"command": " ".join(["python benchmarks/speed/guided_overhead.py", *sys.argv[1:]]), "rows": rows}
    atomic_write_text(args.out, json.dumps(out, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
