"""Scoreboard on the standard problems (issue #18): our planners beside the published values.

Runs planner rows on one domain and writes ``results/standard_problems/scoreboard_<domain>_<group>.json``;
``--table`` merges every summary into the markdown table of docs/standard_problems.md.

    nice -n 10 python -m hybridsa.experiments.scoreboard --domain tiger60 --group pomcp --episodes 100
    python -m hybridsa.experiments.scoreboard --table

Rows (``--group``):
* ``pomcp``: pure POMCP (exact categorical belief, root sampling, random rollouts, UCB1, tree
  reuse) on the compiled back end at fixed simulation budgets;
* ``time``: POMCP at one wall-time budget per decision on both back ends (equal wall time);
* ``ppo``: the PPO actor of ``results/standard_problems/ppo_<domain>.pt`` (benchmarks/peers/train_ppo.py);
* ``guided``: guided search (hybridsa/learn/guided.py: the value head as leaf value, the policy head
  as PUCT prior, prior mix 0.1) with the net of ``results/standard_problems/guided_<domain>.pt``
  (train/train.py, then benchmarks/peers/export_guided.py) at fixed simulation budgets, the domain's
  depth and constant, compiled back end where it lowers;
* ``exact``: the Bayes-optimal finite-horizon policy (Tiger only: its reachable beliefs are few);
* ``random``: uniformly random legal actions;
* ``east`` (RockSample): POMCP whose rollouts move east to the exit (a domain heuristic, for the
  comparison with the published POMCP; not pure POMCP).

Every row plays the same episode seeds ``0 .. episodes-1`` (common random numbers). The return is
the discounted return from the start; the interval is the 95 % t interval of the mean (n = 20-40 episodes here,
where a normal 1.96 would be 3-6 % too narrow).
"""

from __future__ import annotations

import argparse
import json
import platform
import sys
import time
from pathlib import Path

import numpy as np

from hybridsa.domains.rocksample import make_rocksample_problem
from hybridsa.domains.tag import make_tag_problem
from hybridsa.domains.tiger import make_tiger_problem
from hybridsa.experiments.equivalence import t_interval
from hybridsa.experiments.repo import STANDARD_PROBLEMS
from hybridsa.planners.baselines.policies import PolicyPlanner, RandomPolicy
from hybridsa.planners.make import exact, mcts
from hybridsa.planners.search.evaluators import RandomRollout
from hybridsa.planners.search.mcts import MCTSSettings
from hybridsa.runs.episodes import run_episode

OUT = STANDARD_PROBLEMS

DOMAINS = {
    # name: (factory, search settings, simulation budgets, time budget in seconds)
    "tiger60": (
        lambda: make_tiger_problem("reset", 0.85, 0.95, max_steps=60),
        {"max_depth": 20, "exploration": 50.0},
        [100, 1000, 10000],
        0.01,
    ),
    "tag": (
        lambda: make_tag_problem(robot_start=0, max_steps=100),
        {"max_depth": 30, "exploration": 10.0},
        [100, 1000, 10000],
        0.05,
    ),
    "rocksample_7_8": (
        lambda: make_rocksample_problem(7, 8, max_steps=100),
        {"max_depth": 30, "exploration": 10.0},
        [100, 1000, 10000],
        0.05,
    ),
    "rocksample_11_11": (
        lambda: make_rocksample_problem(11, 11, max_steps=100),
        {"max_depth": 30, "exploration": 10.0},
        [100, 1000, 10000],
        0.05,
    ),
}


def summarise(results, label: str, budget, wall: float) -> dict:
    """One row: mean discounted return, its 95 % interval, time per decision, simulations."""
    r = np.array([e.ret for e in results])
    steps = np.array([e.steps for e in results])
    dec = np.array([e.mean_decision_seconds * e.steps for e in results])
    sims = np.array([e.simulations * e.steps for e in results])
    mean, lo, hi = t_interval(r)
    return {
        "planner": label,
        "budget": budget,
        "episodes": len(r),
        "mean": mean,
        "ci95": [lo, hi],
        "sd": float(r.std(ddof=1)),
        "mean_steps": float(steps.mean()),
        "seconds_per_decision": float(dec.sum() / steps.sum()),
        "sims_per_decision": float(sims.sum() / steps.sum()),
        "engines": sorted({e.engine for e in results}),
        "wall_seconds": wall,
    }


def play(problem, make_planner, budget, episodes: int, label: str) -> dict:
    t0 = time.perf_counter()
    planner = make_planner()
    out = []
    for i in range(episodes):
        planner.reset()
        out.append(run_episode(problem, planner, budget, seed=i))
    row = summarise(out, label, budget, time.perf_counter() - t0)
    print(
        f"  {label:<28} budget {budget!s:>8}: {row['mean']:8.3f} [{row['ci95'][0]:.3f}, {row['ci95'][1]:.3f}] "
        f"{1e3 * row['seconds_per_decision']:.2f} ms/decision, {row['sims_per_decision']:.0f} sims, "
        f"{row['wall_seconds']:.0f} s",
        flush=True,
    )
    return row


def rows_for(domain: str, group: str, episodes: int, budgets=None, depth=None, c=None, checkpoint=None) -> list[dict]:
    factory, settings, sim_budgets, seconds = DOMAINS[domain]
    settings = dict(settings, **({} if depth is None else {"max_depth": depth}))
    settings = dict(settings, **({} if c is None else {"exploration": c}))
    tag = ("" if depth is None else f", depth {depth}") + ("" if c is None else f", c {c:g}")
    problem = factory()
    st = MCTSSettings(**settings)

    def search(backend):
        return lambda: mcts(problem, 0, st, evaluator=RandomRollout(batched=False), backend=backend)

    if group == "pomcp":
        return [
            play(problem, search("compiled"), b, episodes, f"POMCP (compiled{tag})") for b in (budgets or sim_budgets)
        ]
    if group == "east":  # RockSample: rollouts that head for the exit (a domain heuristic, not pure POMCP)
        from hybridsa.domains.rocksample import EAST
        from hybridsa.planners.search.policy_table import PolicyTableRollout

        table = np.full(problem.model.num_states, EAST, dtype=np.int64)
        table[problem.model.exit] = problem.model.actions(problem.model.exit)[0]
        return [
            play(
                problem,
                lambda: mcts(problem, 0, st, evaluator=PolicyTableRollout(table), backend="compiled"),
                b,
                episodes,
                f"POMCP, exit-east rollout{tag}",
            )
            for b in (budgets or sim_budgets)
        ]
    if group == "time":
        return [play(problem, search(be), float(seconds), episodes, f"POMCP ({be})") for be in ("compiled", "python")]
    if group == "random":
        return [
            play(
                problem,
                lambda: PolicyPlanner(problem.model, RandomPolicy(problem.model), seed=0),
                None,
                episodes,
                "random",
            )
        ]
    if group == "guided":
        from dataclasses import replace

        from hybridsa.learn.checkpoint import load_checkpoint
        from hybridsa.learn.guided import guided_mcts

        ckpt = Path(checkpoint) if checkpoint else OUT / f"guided_{domain}.pt"
        tag += "" if checkpoint is None else f", {ckpt.stem}"
        gst = replace(st, selection="puct", final="visits")
        rows = [
            play(
                problem,
                lambda: guided_mcts(problem, 0, gst, checkpoint=str(ckpt), prior_mix=0.1, backend="auto"),
                b,
                episodes,
                f"guided (trained net{tag})",
            )
            for b in (budgets or sim_budgets)
        ]
        train = load_checkpoint(ckpt)["train"]
        for row in rows:
            row["train_iterations"], row["train_seconds"] = train["iterations"], train["seconds"]
        return rows
    if group == "exact":
        from hybridsa.planners.solvers.exact import ExactSolver

        row = play(problem, lambda: exact(problem, 0, st), None, episodes, "exact (finite horizon)")
        row["value"] = ExactSolver(problem.model, problem.initial_state, problem.prior, problem.max_steps).value
        print(f"  V* at the start: {row['value']:.4f}")
        return [row]
    if group == "ppo":
        from hybridsa.envs.ppo import ppo_policy
        from hybridsa.learn.checkpoint import load_checkpoint

        ckpt = OUT / f"ppo_{domain}.pt"
        row = play(problem, lambda: ppo_policy(problem, 0, st, str(ckpt)), None, episodes, "PPO (torchrl)")
        train = load_checkpoint(ckpt)["train"]
        row["train_frames"], row["train_seconds"] = train["frames"], train["seconds"]
        return [row]
    raise SystemExit(f"unknown group {group!r}")


def table() -> str:
    """Markdown table of every summary under results/standard_problems/."""
    lines = [
        "| domain | planner | budget | episodes | discounted return [95 % CI] | ms / decision | sims / decision |",
        "| --- | --- | ---: | ---: | --- | ---: | ---: |",
    ]
    rank = {"exact": 0, "pomcp": 1, "time": 2, "east": 3, "guided": 4, "ppo": 5, "random": 6}
    rows = []
    for f in OUT.glob("scoreboard_*.json"):
        data = json.loads(f.read_text())
        for r in data["rows"]:
            b = r["budget"]
            key = (
                list(DOMAINS).index(data["domain"]),
                rank.get(data["group"], 9),
                r["planner"] != "POMCP (compiled)",
                r["planner"],
                -1 if b is None else b,
            )
            rows.append((key, data["domain"], r))
    for _key, domain, r in sorted(rows, key=lambda t: t[0]):
        b = r["budget"]
        bud = "-" if b is None else (f"{b:g} s" if isinstance(b, float) else f"{b:,}")
        lines.append(
            f"| {domain} | {r['planner']} | {bud} | {r['episodes']} | {r['mean']:.2f} "
            f"[{r['ci95'][0]:.2f}, {r['ci95'][1]:.2f}] | {1e3 * r['seconds_per_decision']:.2f} | "
            f"{r['sims_per_decision']:,.0f} |"
        )
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--domain", choices=list(DOMAINS))
    ap.add_argument("--group", choices=["pomcp", "time", "ppo", "exact", "random", "east", "guided"])
    ap.add_argument("--episodes", type=int, default=100)
    ap.add_argument(
        "--budgets", type=int, nargs="*", help="simulation budgets (groups pomcp, east, guided; default per domain)"
    )
    ap.add_argument("--depth", type=int, help="override the domain's search depth (groups pomcp, east, guided)")
    ap.add_argument("--c", type=float, help="override the domain's exploration constant (groups pomcp, east, guided)")
    ap.add_argument("--checkpoint", help="group guided: another net than results/standard_problems/guided_<domain>.pt")
    ap.add_argument("--table", action="store_true", help="print the merged markdown table")
    args = ap.parse_args(argv)
    if args.table:
        print(table())
        return
    if args.domain is None or args.group is None:
        ap.error("--domain and --group are required (or --table)")
    print(f"{args.domain} / {args.group}: {args.episodes} episodes", flush=True)
    rows = rows_for(args.domain, args.group, args.episodes, args.budgets, args.depth, args.c, args.checkpoint)
    OUT.mkdir(parents=True, exist_ok=True)
    suffix = args.group if not args.budgets else f"{args.group}_{'_'.join(map(str, args.budgets))}"
    suffix += ("" if args.depth is None else f"_depth{args.depth}") + ("" if args.c is None else f"_c{args.c:g}")
    suffix += "" if args.checkpoint is None else f"_{Path(args.checkpoint).stem}"
    path = OUT / f"scoreboard_{args.domain}_{suffix}.json"
    meta = {
        "domain": args.domain,
        "group": args.group,
        "command": " ".join(["python -m hybridsa.experiments.scoreboard", *(sys.argv[1:] if argv is None else argv)]),
        "settings": dict(
            DOMAINS[args.domain][1],
            **({} if args.depth is None else {"max_depth": args.depth}),
            **({} if args.c is None else {"exploration": args.c}),
        ),
        "python": platform.python_version(),
        "date_utc": time.strftime("%Y-%m-%d %H:%M", time.gmtime()),
        "rows": rows,
    }
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(meta, indent=1))
    tmp.replace(path)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
