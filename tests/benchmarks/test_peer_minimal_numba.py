"""Tests of the minimal numba POMCP peer (benchmarks/peers/minimal_pomcp_tiger.py) and its benchmark script."""

from __future__ import annotations

import importlib
import sys

import numpy as np

from tests.eval_modules import benchmark_path, load_benchmark

# A real import (the module in sys.modules), not load_benchmark's: numba's cache=True records the module by name, and
# one compiled from a module outside sys.modules is cached as "<dynamic>", which a later normal import cannot load.
if str(benchmark_path("minimal_pomcp_tiger").parent) not in sys.path:
    sys.path.insert(0, str(benchmark_path("minimal_pomcp_tiger").parent))
mp = importlib.import_module("minimal_pomcp_tiger")
UNIFORM = np.array([0.5, 0.5])
# c about the range of a 10-step random-rollout return (hundreds): with the benchmark's c = 50, UCB1 often locks
# onto an opening after one bad rollout of listen (28 of 40 seeds pick listen at 2000 simulations; at c = 500, 40).
C = 500.0


def run(belief=UNIFORM, sims=2000, depth=10, seed=0, c=C):
    return mp.search(np.asarray(belief, dtype=float), sims, depth, 0.95, c, seed)


def test_listen_is_best_at_the_uniform_belief_and_visits_sum_to_the_simulations():
    for seed in range(5):
        q, visits = run(seed=seed)
        assert int(np.argmax(q)) == mp.LISTEN, (seed, q)
        assert int(visits.sum()) == 2000, (seed, visits)
        assert visits.min() > 0  # unvisited actions are tried first
        assert int(np.argmax(visits)) == mp.LISTEN, (seed, visits)


def test_one_step_rewards_at_a_certain_tiger_left():
    # Depth 1, tiger surely left: each root value is that action's one reward, with no noise.
    q, visits = run(belief=[1.0, 0.0], sims=300, depth=1, c=50.0)
    np.testing.assert_array_equal(q, [-1.0, -100.0, 10.0])
    assert int(visits.sum()) == 300 and int(np.argmax(visits)) == mp.OPEN_RIGHT


def test_listen_accuracy_and_the_reset_after_opening():
    run(sims=1, seed=7)  # seeds numba's generator, which the Python calls of tiger_step below continue
    n = 20_000
    heard = [mp.tiger_step(0, mp.LISTEN) for _ in range(n)]
    assert all(x2 == 0 and r == -1.0 for x2, _, r in heard)
    assert abs(np.mean([o == 0 for _, o, _ in heard]) - 0.85) < 0.015  # 6 standard errors
    opened = [mp.tiger_step(1, mp.OPEN_LEFT) for _ in range(n)]
    assert all(r == 10.0 for _, _, r in opened)
    assert (
        abs(np.mean([x2 for x2, _, _ in opened]) - 0.5) < 0.02 and abs(np.mean([o for _, o, _ in opened]) - 0.5) < 0.02
    )


def test_a_seed_gives_the_same_search_and_another_seed_a_different_one():
    q0, v0 = run(seed=3)
    q1, v1 = run(seed=3)
    np.testing.assert_array_equal(q0, q1)
    np.testing.assert_array_equal(v0, v1)
    q2, _ = run(seed=4)
    assert not np.array_equal(q0, q2)


def test_the_benchmark_runs_and_writes_its_output(tmp_path):
    bench = load_benchmark("peer_minimal_numba")
    out = tmp_path / "peer.txt"
    ratio = bench.main(["--sims", "300", "--reps", "1", "--out", str(out)])
    text = out.read_text()
    assert ratio > 0 and f"ratio_sims_per_s={ratio:.2f}" in text
    assert "rep 0:" in text and "greedy root action" in text
