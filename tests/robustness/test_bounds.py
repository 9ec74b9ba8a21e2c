"""Resource bounds (node cap, time budget) and determinism across processes."""

import subprocess
import sys
import tracemalloc

import numpy as np

from hybridsa.domains.tiger import make_tiger, tiger_prior
from hybridsa.planners.search.mcts import MCTS
from hybridsa.types import Budget


def peak_bytes(max_nodes):
    tiger = make_tiger()
    planner = MCTS(tiger, max_depth=12, exploration=50, max_nodes=max_nodes)
    tracemalloc.start()
    planner.plan(0, tiger_prior(tiger), 8000)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return planner.num_nodes, peak


def test_node_cap_bounds_nodes_and_memory():
    n_small, mem_small = peak_bytes(300)
    n_big, mem_big = peak_bytes(None)
    assert n_small == 300 and n_big > 3000
    # Memory follows the node count, not the simulation count.
    assert mem_small < mem_big / 4, (mem_small, mem_big)


def test_time_budget_stops_the_search():
    tiger = make_tiger()
    res = MCTS(tiger, max_depth=10, exploration=50).plan(0, tiger_prior(tiger), Budget(seconds=0.05))
    # The deadline is checked every 16 simulations; the overshoot is reported by
    # benchmarks/speed/throughput.py rather than asserted here (machines are noisy).
    assert res.seconds >= 0.05 and res.simulations > 16


SCRIPT = """
from hybridsa.domains.tiger import make_tiger, tiger_prior
from hybridsa.planners.search.mcts import MCTS
t = make_tiger(); r = MCTS(t, max_depth=8, exploration=30, seed=7).plan(0, tiger_prior(t), 3000)
print(r.action, list(r.visits), [round(float(q), 12) for q in r.q_values])
"""


def test_same_seed_same_result_across_processes():
    outs = {
        subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, check=True).stdout
        for _ in range(2)
    }
    assert len(outs) == 1
    here = MCTS(make_tiger(), max_depth=8, exploration=30, seed=7).plan(0, tiger_prior(make_tiger()), 3000)
    assert outs.pop().split()[0] == str(here.action)
    assert np.all(here.visits >= 0)
