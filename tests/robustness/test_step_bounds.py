"""Out-of-range actions, states and observations raise a clear error (reliability issue, items 6-7).

Before: ``TabularPOMDP.step(s=0, x=0, a=3)`` on Tiger returned another state's row (reward -1,
the tiger moves); ``a=-1`` paid -100 where the true world pays +10; belief updates wrapped a
negative observation; ``BeliefEnv`` passed such actions to the world.
"""

import random

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hybridsa.beliefs.categorical import CategoricalBelief
from hybridsa.beliefs.sparse_categorical import SparseCategoricalBelief
from hybridsa.domains.tag import Tag
from hybridsa.domains.tiger import OPEN_LEFT, make_tiger, tiger_prior
from hybridsa.models.mdp import TabularMDP
from hybridsa.models.sparse_pomdp import SparsePOMDP
from hybridsa.types import ImpossibleObservation, IndexRangeError

FUZZ = settings(max_examples=60, deadline=None)
RNG = random.Random(0)


def tiny_mdp():
    T = np.zeros((3, 2, 3))
    T[:, 0, :] = np.eye(3)
    T[:, 1, :] = [[0, 0.5, 0.5], [0, 0, 1], [0, 0, 1]]
    return TabularMDP(T, [[0, 1], [0, 2], [0, 0]], discount=0.9, terminal=[2])


def grid5():
    from hybridsa.domains.grid5 import make_grid5

    return make_grid5()


def cont():
    from hybridsa.domains.uav_continuous import make_uav_continuous

    return make_uav_continuous(5.0)


def ba():
    from hybridsa.models.ba_momdp import BAMOMDP, SEED_LEVELS

    t = np.asarray(SEED_LEVELS, dtype=float)
    return BAMOMDP(cont(), np.column_stack([1 - t, t]))


def joint():
    from hybridsa.domains.sequential_tasks import make_sequential_problem

    return make_sequential_problem(2, 3).model


# name -> (factory, valid state s, valid hidden x (a factory of the model), S or None, X or None)
MODELS = {
    "tiger": (lambda: make_tiger("reset"), 0, lambda m: 1, 1, 2),
    "tiger_episodic": (lambda: make_tiger("episodic"), 0, lambda m: 0, 2, 2),
    "sparse_tiger": (lambda: SparsePOMDP.from_dense(make_tiger("reset")), 0, lambda m: 1, 1, 2),
    "mdp": (tiny_mdp, 0, lambda m: None, 3, None),
    "tag": (Tag, 0, lambda m: 3, 29, 29),
    "hppmdp": (grid5, 0, lambda m: np.array([0.5, 0.5]), 25, None),
    "contmomdp": (cont, 0, lambda m: [1.0, 0.0], 64, None),
    "bamomdp": (ba, 0, lambda m: m.belief().sample(np.random.default_rng(0)), 64, None),
    "joint": (joint, (0, 0), lambda m: [0.5], None, None),
}
_built: dict = {}


def model(name):
    if name not in _built:
        make, s, hx, S, X = MODELS[name]
        m = make()
        _built[name] = (m, s, hx(m), S, X)
    return _built[name]


def test_tiger_regressions():
    m = make_tiger("reset")
    with pytest.raises(IndexRangeError, match=r"TabularPOMDP.step: action a = 3 is out of range 0..2"):
        m.step(0, 0, 3, RNG)  # was: another state's row, reward -1
    with pytest.raises(IndexRangeError, match=r"action a = -1 is out of range 0..2"):
        m.step(0, 0, -1, RNG)  # was: open-right's -100 where the world pays +10 (tiger left)
    assert m.step(0, 0, OPEN_LEFT, RNG)[2] == -100.0  # the legal call is unchanged
    with pytest.raises(IndexError):  # an IndexError as before for x past the end (and a ValueError)
        m.step(0, 2, 0, RNG)
    with pytest.raises(ValueError, match=r"hidden x = -1 is out of range 0..1"):
        m.step(0, -1, 0, RNG)
    with pytest.raises(IndexRangeError, match=r"state s = 1 is out of range 0..0"):
        m.step(1, 0, 0, RNG)
    with pytest.raises(IndexRangeError, match=r"not an integer index"):
        m.step(0, 0, 1.5, RNG)
    assert m.step(np.int64(0), np.int64(1), np.int64(0), RNG)[0] == 0  # numpy integers are indices


@pytest.mark.parametrize("name", list(MODELS))
@FUZZ
@given(a=st.integers(-(2**40), 2**40))
def test_step_action_range(name, a):
    m, s, x, _S, _X = model(name)
    A = m.num_actions
    if 0 <= a < A:
        if a in m.actions(s):
            assert len(m.step(s, x, a, RNG)) == 5
        return
    with pytest.raises(IndexRangeError, match=rf"action a = {a} is out of range 0\.\.{A - 1}"):
        m.step(s, x, a, RNG)


@pytest.mark.parametrize("name", [n for n, v in MODELS.items() if v[3] is not None])
@FUZZ
@given(s=st.integers(-(2**40), 2**40))
def test_step_state_range(name, s):
    m, s0, x, S, _X = model(name)
    if 0 <= s < S:
        return
    a = m.actions(s0)[0]
    with pytest.raises(IndexRangeError, match=rf"state s = {s} is out of range 0\.\.{S - 1}"):
        m.step(s, x, a, RNG)


@pytest.mark.parametrize("name", [n for n, v in MODELS.items() if v[4] is not None])
@FUZZ
@given(x=st.integers(-(2**40), 2**40))
def test_step_hidden_range(name, x):
    m, s, _x, _S, X = model(name)
    if 0 <= x < X:
        return
    with pytest.raises(IndexRangeError, match=rf"hidden x = {x} is out of range 0\.\.{X - 1}"):
        m.step(s, x, m.actions(s)[0], RNG)


def beliefs():
    tiger = make_tiger("reset")
    sparse = SparsePOMDP.from_dense(tiger)
    tag = Tag()
    return {
        "categorical": (tiger_prior(tiger), 0, 3, 3),
        "sparse": (SparseCategoricalBelief.uniform(2, sparse), 0, 3, 3),
        "outcome": (CategoricalBelief.uniform(tag.num_hidden, tag), 0, 5, tag.num_observations),
    }


BELIEFS = beliefs()


@pytest.mark.parametrize("name", list(BELIEFS))
@FUZZ
@given(a=st.integers(-(2**40), 2**40), o=st.integers(-(2**40), 2**40))
def test_update_ranges(name, a, o):
    b, s, A, Z = BELIEFS[name]
    if 0 <= a < A and 0 <= o < Z:
        try:
            assert b.update(s, a, s, o).log_evidence <= 0.0
        except ImpossibleObservation:  # a legal outcome, not a bounds bug
            pass
        return
    bad = "action a" if not 0 <= a < A else "observation o"
    val, n = (a, A) if bad == "action a" else (o, Z)
    with pytest.raises(IndexRangeError, match=rf"{bad} = {val} is out of range 0\.\.{n - 1}"):
        b.update(s, a, s, o)


def test_tiger_belief_regressions():
    b = tiger_prior(make_tiger("reset"))
    with pytest.raises(IndexRangeError, match="observation o = -1"):
        b.update(0, 0, 0, -1)  # was: an ImpossibleObservation (o = -1 wrapped to "door opened")
    with pytest.raises(IndexRangeError, match="action a = -1"):
        b.update(0, -1, 0, 0)  # was: a silent update with open-right's model
    sb = SparseCategoricalBelief.uniform(2, SparsePOMDP.from_dense(make_tiger("reset")))
    with pytest.raises(IndexRangeError, match="action a = 3"):
        sb.update(0, 3, 0, 0)  # was: state 1's rows read as state 0's


def test_explicit_model_calls_are_checked():
    m = make_tiger("reset")
    b = tiger_prior(m)
    with pytest.raises(IndexRangeError, match="TabularPOMDP.predictive: action a = -1"):
        m.predictive(0, -1, b)
    with pytest.raises(IndexRangeError, match="TabularPOMDP.expected_reward: action a = 3"):
        m.expected_reward(0, 3, b)
    sm = SparsePOMDP.from_dense(m)
    with pytest.raises(IndexRangeError, match="SparsePOMDP.expected_reward: action a = -1"):
        sm.expected_reward(0, -1, b)
    with pytest.raises(IndexRangeError, match="SparsePOMDP.transition_block: action a = -1"):
        sm.predictive(0, -1, b)


def test_belief_env_refuses_an_out_of_range_action_before_anything_moves():
    torch = pytest.importorskip("torch")
    from hybridsa.domains.rocksample import make_rocksample_problem
    from hybridsa.envs import BatchedBeliefEnv, BeliefEnv

    # RockSample's own fast step wraps a = -1 to a move: the env must check, not the model
    problem = make_rocksample_problem(n=3, k=1, max_steps=5)
    env = BeliefEnv(problem, seed=0)
    td = env.reset()
    before = (env._s, env.hidden, env.belief, env._t)
    for bad in (-1, problem.model.num_actions):
        td["action"] = torch.tensor(bad)
        with pytest.raises(IndexRangeError, match=rf"BeliefEnv.step: action = {bad} is out of range 0\.\.5"):
            env.step(td)
        assert (env._s, env.hidden, env.belief, env._t) == before
    benv = BatchedBeliefEnv(problem, 2, seed=0)
    td = benv.reset()
    td["action"] = torch.tensor([0, -1])
    with pytest.raises(IndexRangeError, match=r"action of copy 1 = -1 is out of range 0\.\.5"):
        benv.step(td)
    assert benv._t == [0, 0]  # copy 0 did not step either


@pytest.mark.parametrize("a", [-1, -5, 13, 10**6])
def test_rocksample_step_refuses_an_out_of_range_action(a):
    """A negative action indexed the move table from the end: ``step(s, x, -1)`` moved the robot."""
    from hybridsa.domains.rocksample import make_rocksample_problem

    p = make_rocksample_problem(7, 8)
    with pytest.raises(IndexRangeError, match=rf"RockSample.step: action a = {a} is out of range 0\.\.12"):
        p.model.step(p.initial_state, 0, a, RNG)
    assert len(p.model.step(p.initial_state, 0, 0, RNG)) == 5


@pytest.mark.parametrize("a", [-1, 2, 7])
def test_skill_game_world_refuses_an_out_of_range_action(a):
    """Any action but the human's shot as the autonomous player."""
    from hybridsa.domains.skill_game import make_skill_game_problem

    p = make_skill_game_problem(games=10)
    x = p.sample_hidden(np.random.default_rng(0))
    with pytest.raises(IndexRangeError, match=rf"SkillGame.step: action a = {a} is out of range 0\.\.1"):
        p.env.step(p.initial_state, x, a, RNG)
    assert len(p.env.step(p.initial_state, x, 0, RNG)) == 5
