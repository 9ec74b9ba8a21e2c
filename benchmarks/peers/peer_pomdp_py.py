"""Peer benchmark: our POMCP vs pomdp_py's Cython POMCP on the same Tiger, in one process.

Both plan the continuing ("reset") Tiger of pomdp_py with the same depth, discount, UCB1
exploration constant and uniformly random rollout policy.  pomdp_py keeps a particle belief
(1000 particles, its default use); ours keeps the exact categorical belief.

1. Speed: alternating runs from the initial belief with a fresh tree, ``--sims`` simulations
   each; the median simulations per second of each side.
2. Return: ``--episodes`` episodes of ``--steps`` real steps for each side at equal simulations
   per step, with tree re-use; mean discounted return with a 95% interval.  The true world is
   the same Tiger simulated by one seeded stream per episode, shared by both sides.

Our side runs on both back ends: the Python engine (``MCTS``) and the compiled one
(``CompiledMCTS``, hybridsa/planners/search/compiled/); the compiled engine's first call (loading or
compiling the kernel) is timed on its own and kept out of the speed.

Last lines printed: ``ratio_compiled_sims_per_s=<compiled / pomdp_py>`` and then
``ratio_sims_per_s=<Python engine / pomdp_py>``.

    python benchmarks/peers/peer_pomdp_py.py                     # full (>= 200 episodes)
    python benchmarks/peers/peer_pomdp_py.py --episodes 20       # quick
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os
import random
import statistics
import sys
import time
from pathlib import Path

import pomdp_py
from pomdp_py.problems.tiger.tiger_problem import TigerAction, TigerObservation, TigerProblem, TigerState

from hybridsa.domains.tiger import make_tiger, tiger_prior
from hybridsa.experiments.equivalence import t_interval
from hybridsa.experiments.repo import code_version
from hybridsa.experiments.results import atomic_write_text
from hybridsa.planners.search.compiled import CompiledMCTS
from hybridsa.planners.search.mcts import MCTS, MCTSSettings

ACTION_NAMES = {0: "listen", 1: "open-left", 2: "open-right"}
NAME_TO_ACTION = {v: k for k, v in ACTION_NAMES.items()}
OBS_NAMES = {0: "tiger-left", 1: "tiger-right"}
OBS_FROM_NAME = {v: k for k, v in OBS_NAMES.items()}


def pomdp_py_agent(sims: int, depth: int, gamma: float, c: float, particles: int = 1000):
    init = pomdp_py.Histogram({TigerState("tiger-left"): 0.5, TigerState("tiger-right"): 0.5})
    problem = TigerProblem(0.15, TigerState("tiger-left"), init)
    problem.agent.set_belief(pomdp_py.Particles.from_histogram(init, num_particles=particles), prior=True)
    planner = pomdp_py.POMCP(
        max_depth=depth,
        discount_factor=gamma,
        num_sims=sims,
        exploration_const=c,
        rollout_policy=problem.agent.policy_model,
        show_progress=False,
    )
    return problem, planner


def header_lines(script: str, argv: list[str] | None) -> list[str]:
    """A benchmark output's first two lines: the command, then the date, the commit and the machine's load."""
    return [
        f"# python {script} {' '.join(argv if argv is not None else sys.argv[1:])}",
        (
            f"# {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, commit {code_version()}, load average "
            f"{' '.join(f'{v:.1f}' for v in os.getloadavg())} ({os.cpu_count()} cores)"
        ),
    ]


def ours(sims: int, depth: int, gamma: float, c: float, seed: int, final: str = "q", engine=MCTS):
    model = make_tiger("reset", discount=gamma)
    planner = engine(model, MCTSSettings(max_depth=depth, exploration=c, seed=seed, final=final))
    return model, planner


def speed(args) -> tuple[float, float, float, float]:
    """Median simulations/s over alternating fresh-tree searches: (Python engine, pomdp_py,
    compiled engine, compiled first-call seconds)."""
    theirs, mine, compiled = [], [], []
    random.seed(args.seed)
    model, mcts = ours(10, args.depth, args.gamma, args.c, seed=args.seed, engine=CompiledMCTS)
    t = time.perf_counter()
    mcts.plan(0, tiger_prior(model), 10)  # the first call loads (or compiles) the kernel
    first = time.perf_counter() - t
    for rep in range(args.reps):
        problem, planner = pomdp_py_agent(args.sims, args.depth, args.gamma, args.c)
        t = time.perf_counter()
        planner.plan(problem.agent)
        theirs.append(planner.last_num_sims / (time.perf_counter() - t))
        model, mcts = ours(args.sims, args.depth, args.gamma, args.c, seed=args.seed + rep)
        res = mcts.plan(0, tiger_prior(model), args.sims)
        mine.append(res.simulations / res.seconds)
        model, mcts = ours(
            args.compiled_sims, args.depth, args.gamma, args.c, seed=args.seed + rep, engine=CompiledMCTS
        )
        res = mcts.plan(0, tiger_prior(model), args.compiled_sims)
        compiled.append(res.simulations / res.seconds)
    return statistics.median(mine), statistics.median(theirs), statistics.median(compiled), first


def episode_pomdp_py(args, ep: int) -> float:
    world = make_tiger("reset")
    env_rng = random.Random(10_000 + ep)
    x = int(env_rng.random() < 0.5)
    random.seed(20_000 + ep)  # pomdp_py's models draw from the global stream
    problem, planner = pomdp_py_agent(args.ep_sims, args.depth, args.gamma, args.c)
    ret, disc = 0.0, 1.0
    for _ in range(args.steps):
        a = NAME_TO_ACTION[planner.plan(problem.agent).name]
        _, x, r, _, o = world.step(0, x, a, env_rng)
        ret += disc * r
        disc *= args.gamma
        obs, act = TigerObservation(OBS_NAMES[o]), TigerAction(ACTION_NAMES[a])
        problem.agent.update_history(act, obs)
        with contextlib.redirect_stdout(io.StringIO()):  # silence "Particle reinvigoration ..."
            planner.update(problem.agent, act, obs)
    return ret


def episode_ours(args, ep: int, engine=MCTS) -> float:
    world = make_tiger("reset")
    env_rng = random.Random(10_000 + ep)
    x = int(env_rng.random() < 0.5)
    model, mcts = ours(args.ep_sims, args.depth, args.gamma, args.c, seed=30_000 + ep, final=args.final, engine=engine)
    belief = tiger_prior(model)
    ret, disc = 0.0, 1.0
    for _ in range(args.steps):
        a = mcts.plan(0, belief, args.ep_sims).action
        _, x, r, _, o = world.step(0, x, a, env_rng)
        ret += disc * r
        disc *= args.gamma
        belief = belief.update(0, a, 0, o)
        mcts.advance(a, o)
    return ret


def ci95(xs) -> tuple[float, float]:
    """Mean and the half-width of its 95 % t-interval."""
    m, low, high = t_interval(xs)
    return m, (high - low) / 2


def main(argv=None) -> float:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sims", type=int, default=5000, help="simulations per timed search")
    ap.add_argument("--reps", type=int, default=7)
    ap.add_argument(
        "--compiled-sims",
        type=int,
        default=50_000,
        help="simulations per timed compiled search (5000 take ~10 ms: too short to time well)",
    )
    ap.add_argument("--depth", type=int, default=10)
    ap.add_argument("--gamma", type=float, default=0.95)
    ap.add_argument("--c", type=float, default=50.0, help="UCB1 exploration constant (pomdp_py's Tiger example)")
    ap.add_argument("--episodes", type=int, default=200)
    ap.add_argument("--steps", type=int, default=10)
    ap.add_argument("--ep-sims", type=int, default=1000, help="simulations per real step in the return study")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument(
        "--final", choices=["q", "visits"], default="q", help="our final-action rule; 'q' is pomdp_py's (argmax value)"
    )
    ap.add_argument("--out", type=Path, help="also write the output here (atomically), with the machine's load")
    args = ap.parse_args(argv)
    lines: list[str] = []

    def emit(line: str = "") -> None:  # stdout, and the --out file
        print(line, flush=True)
        lines.append(line)

    for line in header_lines("benchmarks/peers/peer_pomdp_py.py", argv):
        emit(line)
    mine, theirs, compiled, first = speed(args)
    emit(
        f"speed: depth={args.depth} gamma={args.gamma} c={args.c} sims/search={args.sims} "
        f"(compiled {args.compiled_sims}) reps={args.reps}"
    )
    emit(f"  hybridsa MCTS (python)  : {mine:10.0f} sims/s")
    emit(f"  hybridsa MCTS (compiled): {compiled:10.0f} sims/s   (first call {first:.2f} s)")
    emit(f"  pomdp_py POMCP          : {theirs:10.0f} sims/s")
    if args.episodes > 0:
        t = time.perf_counter()
        r_comp = [episode_ours(args, ep, engine=CompiledMCTS) for ep in range(args.episodes)]
        t_comp = time.perf_counter() - t
        t = time.perf_counter()
        r_ours = [episode_ours(args, ep) for ep in range(args.episodes)]
        t_ours = time.perf_counter() - t
        t = time.perf_counter()
        r_theirs = [episode_pomdp_py(args, ep) for ep in range(args.episodes)]
        t_theirs = time.perf_counter() - t
        (mo, ho), (mt, ht), (mc, hc) = ci95(r_ours), ci95(r_theirs), ci95(r_comp)
        emit(f"return: {args.episodes} episodes x {args.steps} steps, {args.ep_sims} sims/step, discounted")
        emit(f"  hybridsa MCTS (python)  : {mo:8.2f} ± {ho:.2f}   ({t_ours:.1f} s)")
        emit(f"  hybridsa MCTS (compiled): {mc:8.2f} ± {hc:.2f}   ({t_comp:.1f} s)")
        emit(f"  pomdp_py POMCP          : {mt:8.2f} ± {ht:.2f}   ({t_theirs:.1f} s)")
    emit(f"ratio_compiled_to_python={compiled / mine:.2f}")
    emit(f"ratio_compiled_sims_per_s={compiled / theirs:.2f}")
    ratio = mine / theirs
    emit(f"ratio_sims_per_s={ratio:.2f}")
    emit(f"# load average at the end {' '.join(f'{v:.1f}' for v in os.getloadavg())}")
    if args.out is not None:
        atomic_write_text(args.out, "\n".join(lines) + "\n")
    return ratio


if __name__ == "__main__":
    main()
