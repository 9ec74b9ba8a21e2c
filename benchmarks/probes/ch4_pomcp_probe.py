"""POMCP settings on the UAV SO-SAS (Ch.4): mean return over the same seeds, two processes.

    python benchmarks/probes/ch4_pomcp_probe.py NF EPISODES SIMS:C:DEPTH:LEAF [...]

LEAF 0 = random rollouts (POMCP's default), 1 = the observable-profile MDP value V(s, x) at the leaf
(clairvoyant about the sampled profile).  Every configuration meets the same seeds 0..EPISODES-1
(common random numbers); one planner per process is reused across its episodes.  Example (docs/ch4.md):

    python benchmarks/probes/ch4_pomcp_probe.py 3 2000 10000:60:40:0 10000:60:12:0 1000:60:12:0 1000:60:12:1
"""

import sys
import time
from multiprocessing import Pool

import numpy as np

from hybridsa.domains.uav import make_uav_problem
from hybridsa.planners.baselines.mdp_baselines import observable_profile_mdp
from hybridsa.planners.make import mcts
from hybridsa.planners.search.evaluators import RandomRollout, ValueTable
from hybridsa.planners.search.mcts import MCTSSettings
from hybridsa.planners.solvers.value_iteration import value_iteration
from hybridsa.runs.episodes import run_episode

BACKEND = "python"  # the numbers in docs/ch4.md came from the Python engine


def _returns(args) -> list[float]:
    nf, sims, c, depth, leaf, seeds = args
    p = make_uav_problem(n_f_d=nf)
    m = p.model
    if leaf == 1:
        evaluator = ValueTable(value_iteration(observable_profile_mdp(m)).V.reshape(m.num_states, m.num_hidden))
    else:
        evaluator = RandomRollout()
    planner = mcts(p, 1, MCTSSettings(max_depth=depth, exploration=c), evaluator=evaluator, backend=BACKEND)
    return [run_episode(p, planner, sims, sd).ret for sd in seeds]


def main(argv: list[str]) -> None:
    nf, n = float(argv[0]), int(argv[1])
    with Pool(2) as pool:
        for spec in argv[2:]:
            sims, c, depth, leaf = spec.split(":")
            t0 = time.time()
            jobs = [(nf, int(sims), float(c), int(depth), int(leaf), list(range(n))[i::2]) for i in range(2)]
            r = np.concatenate(pool.map(_returns, jobs))
            print(
                f"n_f={nf:g} sims={sims} c={c} depth={depth} leaf={leaf}: {r.mean():.2f} ± "
                f"{1.96 * r.std(ddof=1) / np.sqrt(len(r)):.2f}  ({time.time() - t0:.0f} s)",
                flush=True,
            )


if __name__ == "__main__":
    main(sys.argv[1:])
