"""JointSAModel.lower(): the joint arrays equal the joint model's actions, step and predictive."""

from __future__ import annotations

import itertools
import random

import numpy as np
import pytest

from hybridsa.domains.navigation import make_navigation_problem
from hybridsa.domains.sequential_tasks import make_sequential_problem
from hybridsa.models.joint_lowering import estimate_joint_lowering, lower_joint
from hybridsa.types import ModelError
from tests.models.test_lowered import row_probs


def small_problems():
    return {
        "seq_2x3": make_sequential_problem(2, 3),
        "seq_3x2": make_sequential_problem(3, 2),
        "nav_fixed_2x3": make_navigation_problem("fixed", num_robots=2, segments=3),
        "nav_grid_2x3": make_navigation_problem("grid", num_robots=2, size=3),  # 4 choices per robot
    }


def joint_states(model):
    return list(itertools.product(*[range(r.num_states) for r in model.robots]))


@pytest.fixture(scope="module", params=list(small_problems()))
def lowered(request):
    p = small_problems()[request.param]
    return p, p.model.lower()


def test_states_and_legal_actions_in_the_models_order(lowered):
    p, L = lowered
    m = p.model
    assert (L.family, L.hidden, L.num_hidden, L.theta_dim) == ("joint", "theta", 1, m.dim)
    states = joint_states(m)
    assert L.num_states == L.num_observations == len(states)
    for s in states:
        i = L.state_id(s)
        assert L.legal[i, : L.legal_count[i]].tolist() == list(m.actions(s))
        assert bool(L.terminal[i]) == m.is_terminal(s)
    assert sorted(L.state_id(s) for s in states) == list(range(len(states)))


def test_rows_equal_the_product_of_local_rows_at_random_theta(lowered):
    """Each outcome's probability is the human robot's polynomial times the others' constants."""
    p, L = lowered
    m = p.model
    rng = np.random.default_rng(0)
    for s in joint_states(m)[::3]:
        theta = rng.random(m.dim)
        for a in m.actions(s):
            r = L.state_id(s) * L.num_actions + a
            if m.is_terminal(s):
                assert L.row_start[r] == L.row_start[r + 1]
                continue
            _, la = m.local_actions(a)
            want = {}
            locs = [
                [(si, 1.0)] if rb.model.is_terminal(si) else list(rb.model.outcome_probs(si, ai, theta).items())
                for rb, si, ai in zip(m.robots, s, la)
            ]
            for combo in itertools.product(*locs):
                s2 = tuple(c[0] for c in combo)
                want[(L.state_id(s2), 0, L.state_id(s2))] = float(np.prod([c[1] for c in combo]))
            got = row_probs(L, r, theta)
            assert got.keys() == want.keys()
            for k, v in want.items():
                assert got[k] == pytest.approx(v, abs=1e-12)
            h, _ = m.local_actions(a)
            assert bool(L.row_const[r]) == (h is None or m.robots[h].model._fast[(s[h], la[h])][1] is not None)


def test_rows_at_the_prior_mean_equal_predictive(lowered):
    """The human's probabilities are affine in θ, so the row at E[θ] is the prior predictive."""
    p, L = lowered
    m = p.model
    mean = np.asarray(p.prior.mean(), dtype=float)
    for s in joint_states(m)[1::6]:
        if m.is_terminal(s):
            continue
        for a in m.actions(s):
            got = row_probs(L, L.state_id(s) * L.num_actions + a, mean)
            want = {L.state_id(s2): q for s2, _, q in m.predictive(s, a, p.prior)}
            assert {k[0]: v for k, v in got.items() if v > 1e-15} == pytest.approx(want, abs=1e-12)


def test_rewards_and_done_equal_step(lowered):
    p, L = lowered
    m = p.model
    rng, nprng = random.Random(1), np.random.default_rng(1)
    states = [s for s in joint_states(m) if not m.is_terminal(s)]
    for s in [states[i] for i in nprng.choice(len(states), min(40, len(states)), replace=False)]:
        theta = nprng.random(m.dim).tolist()
        for a in m.actions(s):
            r = L.state_id(s) * L.num_actions + a
            by_s2 = {int(L.out_s2[k]): k for k in range(L.row_start[r], L.row_start[r + 1])}
            for _ in range(5):
                s2, _, rew, done, o = m.step(s, theta, a, rng)
                k = by_s2[L.state_id(s2)]
                assert L.out_reward[k] == pytest.approx(rew, abs=1e-12)
                assert bool(L.out_done[k]) == done and L.out_o[k] == L.state_id(o)


def test_step_frequencies_match_a_theta_row():
    """Sampling JointSAModel.step 4000 times reproduces a θ-row's lowered probabilities."""
    p = make_navigation_problem("fixed", num_robots=2, segments=3)
    m, L = p.model, p.model.lower()
    s, theta = (0, 0), [0.3, 0.8]
    a = m.encode(1, (0, 0))  # the human to robot 1: its row depends on θ
    r = L.state_id(s) * L.num_actions + a
    assert not L.row_const[r]
    probs = {k[0]: v for k, v in row_probs(L, r, theta).items()}
    rng = random.Random(0)
    n = 4000
    counts = dict.fromkeys(probs, 0)
    for _ in range(n):
        counts[L.state_id(m.step(s, theta, a, rng)[0])] += 1
    for k, q in probs.items():
        assert abs(counts[k] / n - q) < 4 * np.sqrt(q * (1 - q) / n) + 1e-9


def test_estimate_is_exact_and_large_models_are_refused():
    p = make_navigation_problem("fixed", num_robots=2, segments=3)
    L, est = p.model.lower(), estimate_joint_lowering(p.model)
    assert est.outcomes == len(L.out_s2) and est.terms == len(L.term_coef) and est.factors == len(L.fac_var)
    assert est.legal_pairs == int(L.legal_count[~L.terminal].sum()) + int(L.legal_count[L.terminal].sum())
    with pytest.raises(ModelError, match="49 joint states x 3 actions, 339 outcomes"):
        lower_joint(p.model, max_bytes=5000)
    # Past the cap on rows alone the estimate is a bound from the local maxima (no joint arrays).
    bound = estimate_joint_lowering(p.model, max_bytes=100)
    assert bound.outcomes == 49 * 3 * 2 * 2 >= est.outcomes


def test_state_encoder_refuses_bad_states():
    L = make_sequential_problem(2, 3).model.lower()
    with pytest.raises(ValueError, match="2 local states"):
        L.state_id((0,))
    with pytest.raises(ValueError, match="outside 0..7"):
        L.state_id((0, 8))
