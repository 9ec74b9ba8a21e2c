"""Guided search, Python against compiled: simulations per second side by side in one process.

Guided search is the engine with the network's value head at new leaves and its policy head as
PUCT prior (hybridsa/learn/guided.py); ``backend="python"`` runs it on the Python engine with
NetValue / NetPrior (NumpyNet forwards, a memo of equal beliefs, node beliefs updated in Python),
``backend="compiled"`` on the numba kernel with hybridsa/planners/search/compiled/guided_leaf.py (node
beliefs, features, MLP forward and prior in the kernel).  For each domain it reports the median
sims/s over ``--reps`` fresh searches from the start state (a fresh Guide each, as eval builds one
per episode), the ratio, the network forward passes per simulation of each back end, and the
compiled engine's sims/s with its memo of network outputs off (every new node runs the MLP).

The network is conf/net/mlp.yaml's shape (64 x 2, ReLU) randomly initialised with its value head
scaled to the domain's return scale, or a trained checkpoint (``--checkpoint DOMAIN=PATH``); the
settings are conf/planner/pomcp_guided.yaml's (depth 20, c = 20, PUCT, prior mix 0.1).

    python benchmarks/speed/guided_throughput.py                      # tiger uav skill_game
    python benchmarks/speed/guided_throughput.py --domains tiger --sims 5000 --reps 5
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import torch

from hybridsa.experiments.config import register_configs
from hybridsa.experiments.repo import REPO_ROOT
from hybridsa.learn.features import FeatureEncoder, FeatureSpec
from hybridsa.learn.guide import Guide, load_guide
from hybridsa.learn.guided import guided_mcts
from hybridsa.learn.nets import BeliefNet, NetConfig, NumpyNet
from hybridsa.planners.search.mcts import MCTSSettings

ROOT = REPO_ROOT


def load_problem(domain: str):
    from hydra import compose, initialize_config_dir
    from hydra.utils import instantiate

    register_configs()
    with initialize_config_dir(version_base="1.3", config_dir=str(ROOT / "conf")):
        cfg = compose("eval", overrides=[f"domain={domain}"])
    return instantiate(cfg.domain.factory)


def random_guide(problem, depth: int, seed: int = 0) -> tuple[NumpyNet, FeatureEncoder]:
    """conf/net/mlp.yaml's net, random init; value head scaled to ±|reward| magnitudes of the model."""
    enc = FeatureEncoder(problem.model, problem.prior, FeatureSpec(max_togo=depth), problem.initial_state)
    torch.manual_seed(seed)
    net = BeliefNet(enc.size, problem.model.num_actions, NetConfig(64, 2, "relu"))
    scale = float(np.abs(problem.model.lower().out_reward).max())
    net.value_scale.fill_(scale)
    return NumpyNet(net), enc


def speeds(problem, make_guide, settings: MCTSSettings, sims: int, reps: int, steps_left) -> dict:
    """``{engine: (median sims/s, forwards per simulation)}`` over ``reps`` fresh searches each, for
    "python", "compiled" and "no memo" (compiled with its network-output memo off); the engines
    alternate rep by rep, so a change in the machine's load hits all alike."""
    from hybridsa.learn.guided import lower_guide
    from hybridsa.planners.search.compiled.guided import CompiledGuidedMCTS
    from hybridsa.planners.search.compiled.planner import lowered_of

    def no_memo(seed, guide):
        return CompiledGuidedMCTS(
            problem.model,
            replace(settings, seed=seed),
            guide=lower_guide(guide, lowered_of(problem.model)),
            prior_mix=0.1,
            memo_slots=1,
        )

    got = {"python": ([], []), "compiled": ([], []), "no memo": ([], [])}
    for rep in range(reps):
        for engine, (rates, fwd) in got.items():
            if engine == "no memo":
                planner = no_memo(rep, make_guide())
            else:
                planner = guided_mcts(problem, rep, settings, guide=make_guide(), prior_mix=0.1, backend=engine)
            res = planner.plan(problem.initial_state, problem.prior, sims, steps_left=steps_left)
            assert res.info["engine"] == ("compiled" if engine == "no memo" else engine), res.info
            rates.append(res.simulations / res.seconds)
            fwd.append(res.info["net_forwards"] / res.simulations)
    return {b: (statistics.median(r), statistics.median(f)) for b, (r, f) in got.items()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--domains", nargs="+", default=["tiger", "uav", "skill_game"])
    ap.add_argument("--sims", type=int, default=2000)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--depth", type=int, default=20)
    ap.add_argument("--checkpoint", nargs="*", default=[], help="DOMAIN=PATH of a trained checkpoint")
    ap.add_argument("--out", default=str(ROOT / "benchmarks/results/guided_compiled.txt"))
    args = ap.parse_args()
    ckpts = dict(kv.split("=", 1) for kv in args.checkpoint)
    settings = MCTSSettings(max_depth=args.depth, exploration=20.0, selection="puct", final="visits")
    lines = [
        (
            f"# python benchmarks/speed/guided_throughput.py --domains {' '.join(args.domains)} --sims {args.sims} "
            f"--reps {args.reps} --depth {args.depth}" + "".join(f" --checkpoint {kv}" for kv in args.checkpoint)
        ),
        (
            f"# {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, load average "
            f"{os.getloadavg()[0]:.1f} (2 shared cores); fresh tree per search; median of reps"
        ),
        (
            f"{'domain':<12} {'depth':>5} {'net':<24} {'python sims/s':>14} {'compiled sims/s':>16} {'ratio':>7} "
            f"{'fwd/sim py':>10} {'fwd/sim co':>10} {'no-memo sims/s':>15}"
        ),
    ]
    print("\n".join(lines), flush=True)
    for domain in args.domains:
        problem = load_problem(domain)
        if domain in ckpts:
            loaded = load_guide(ckpts[domain], problem)
            net, enc, label = loaded.net, loaded.encoder, "trained " + Path(ckpts[domain]).name
        else:
            net, enc = random_guide(
                problem, min(args.depth, problem.max_steps if problem.finite_horizon else args.depth)
            )
            label = f"random 64x2 D={enc.size}"

        def make(net=net, enc=enc):
            return Guide(net, enc)  # a fresh memo per search, as eval has

        steps_left = problem.max_steps if problem.finite_horizon else None  # as eval passes it
        depth = min(args.depth, steps_left or args.depth)
        guided_mcts(problem, 0, settings, guide=make(), backend="compiled").plan(
            problem.initial_state, problem.prior, 10, steps_left=steps_left
        )  # load the kernel
        got = speeds(problem, make, settings, args.sims, args.reps, steps_left)
        (py, fpy), (co, fco), (nm, _) = got["python"], got["compiled"], got["no memo"]
        line = (
            f"{domain:<12} {depth:>5} {label:<24} {py:>14,.0f} {co:>16,.0f} {co / py:>7.1f} {fpy:>10.3f} "
            f"{fco:>10.3f} {nm:>15,.0f}"
        )
        print(line, flush=True)
        lines.append(line)
    Path(args.out).write_text("\n".join(lines) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
