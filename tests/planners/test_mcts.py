import numpy as np
import pytest

from hybridsa.beliefs.categorical import CategoricalBelief
from hybridsa.domains.tiger import LISTEN, OPEN_LEFT, make_tiger, tiger_prior
from hybridsa.models.mdp import TabularMDP
from hybridsa.planners.search.evaluators import PolicyRollout, RandomRollout, ValueTable
from hybridsa.planners.search.mcts import MCTS, MCTSSettings
from hybridsa.planners.search.plugins import ActionPrior
from hybridsa.planners.solvers.value_iteration import finite_horizon
from hybridsa.types import Budget
from tests.contracts import check_planner

POINT = CategoricalBelief([1.0])  # MDPs have no hidden part: x is always 0


def bandit():
    # One decision then a terminal state; rewards 1, 2, 0.5.
    T = np.zeros((2, 3, 2))
    T[:, :, 1] = 1.0
    return TabularMDP(T, [[1.0, 2.0, 0.5], [0.0, 0.0, 0.0]], discount=1.0, terminal=[1])


def random_mdp(seed, S=5, A=3, discount=0.9):
    rng = np.random.default_rng(seed)
    T = rng.dirichlet(np.ones(S) * 0.5, size=(S, A))
    R = rng.normal(size=(S, A))
    return TabularMDP(T, R, discount=discount)


def test_bandit_q_values_exact():
    res = MCTS(bandit(), max_depth=3, exploration=1.0).plan(0, POINT, 300)
    np.testing.assert_allclose(res.q_values, [1.0, 2.0, 0.5], rtol=0, atol=1e-12)
    assert res.action == 1 and res.visits.sum() == 300 and res.simulations == 300


def test_contract():
    check_planner(MCTS(bandit(), max_depth=3), 0, POINT, bandit())
    tiger = make_tiger()
    check_planner(MCTS(tiger, max_depth=5, exploration=20), 0, tiger_prior(tiger), tiger)


def test_tiger_horizon_one_and_two_by_hand():
    tiger = make_tiger("reset", discount=0.95)
    b = tiger_prior(tiger)
    # Horizon 1: listen = -1; opening = 0.5*10 + 0.5*(-100) = -45.
    r1 = MCTS(tiger, max_depth=1, exploration=400, seed=1).plan(0, b, 20000)
    assert r1.action == LISTEN
    assert r1.q_values[LISTEN] == pytest.approx(-1.0, abs=1e-12)
    assert r1.visits[OPEN_LEFT] > 400  # SE of the open estimate < 55/sqrt(400) = 2.75
    assert r1.q_values[OPEN_LEFT] == pytest.approx(-45.0, abs=11.0)
    # Horizon 2: after one listen the belief is 0.85/0.15, where opening is worth
    # 0.85*10 - 0.15*100 = -6.5 < -1, so V2 = -1 + 0.95*(-1) = -1.95; opening first gives
    # -45 + 0.95*(-1) = -45.95.
    r2 = MCTS(tiger, max_depth=2, exploration=30, seed=2).plan(0, b, 60000)
    assert r2.action == LISTEN
    assert r2.q_values[LISTEN] == pytest.approx(-1.95, abs=0.15)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_converges_to_value_iteration_action(seed):
    mdp = random_mdp(seed)
    H = 4
    fh = finite_horizon(mdp, H)
    for s in range(mdp.num_states):
        q = fh.Q[H - 1, s]
        gap = np.sort(q)[-1] - np.sort(q)[-2]
        if gap < 0.1:
            continue  # too close to call with a finite budget
        res = MCTS(mdp, max_depth=H, exploration=2.0, seed=seed, final="visits").plan(s, POINT, 20000)
        assert res.action == fh.policy[H - 1, s], (s, res.q_values, q)
        np.testing.assert_allclose(res.q_values[res.action], q.max(), atol=0.15)


def test_random_rollout_batched_and_sequential_are_unbiased():
    mdp = random_mdp(7)
    d, s = 6, 2
    # Exact value of the uniformly random policy over d steps.
    P = mdp.T.mean(axis=1)
    r = mdp.R.mean(axis=1)
    V = np.zeros(mdp.num_states)
    for _ in range(d):
        V = r + mdp.discount * P @ V
    for batched in (True, False):
        ev = RandomRollout(batched=batched)
        ev.bind(mdp, mdp.discount, np.random.default_rng(5))
        import random

        rr = random.Random(6)
        xs = np.array([ev.evaluate(s, 0, d, rr) for _ in range(20000)])
        assert abs(xs.mean() - V[s]) < 4 * xs.std() / np.sqrt(len(xs)), (batched, xs.mean(), V[s])


def test_value_table_leaf_and_policy_rollout():
    mdp = bandit()
    res = MCTS(mdp, max_depth=3, evaluator=ValueTable(np.zeros(2))).plan(0, POINT, 50)
    assert res.action == 1
    res = MCTS(mdp, max_depth=3, evaluator=PolicyRollout(lambda s, x, r: 0)).plan(0, POINT, 50)
    assert res.action == 1


def test_same_seed_same_result_and_time_budget():
    tiger = make_tiger()
    b = tiger_prior(tiger)
    a = MCTS(tiger, max_depth=8, exploration=20, seed=11).plan(0, b, 2000)
    c = MCTS(tiger, max_depth=8, exploration=20, seed=11).plan(0, b, 2000)
    np.testing.assert_array_equal(a.visits, c.visits)
    np.testing.assert_array_equal(a.q_values, c.q_values)
    res = MCTS(tiger, max_depth=8, exploration=20).plan(0, b, Budget(seconds=0.1))
    assert 0.1 <= res.seconds < 0.5 and res.simulations > 10


def test_tree_reuse_keeps_subtree_statistics():
    tiger = make_tiger()
    b = tiger_prior(tiger)
    p = MCTS(tiger, max_depth=6, exploration=20, seed=3)
    p.plan(0, b, 3000)
    t = p.tree
    child = t.child(t.root, LISTEN, 0)
    kept_visits, kept_n = t.visits[child], list(t.child_n[child])
    p.advance(LISTEN, 0)
    assert t.root == 0 and t.visits[0] == kept_visits and t.child_n[0] == kept_n
    res = p.plan(0, b.update(0, LISTEN, 0, 0), 1000)
    assert res.visits.sum() == kept_visits + 1000
    p.advance(LISTEN, 2)  # an observation the tree never saw: a fresh tree next time
    assert t.root is None


def test_node_cap_is_respected():
    tiger = make_tiger()
    p = MCTS(tiger, max_depth=10, exploration=20, max_nodes=50)
    p.plan(0, tiger_prior(tiger), 5000)
    assert p.num_nodes == 50


def test_puct_with_uniform_prior_finds_bandit_arm():
    res = MCTS(bandit(), max_depth=2, selection="puct", exploration=1.0).plan(0, POINT, 500)
    assert res.action == 1


def test_bad_settings_rejected():
    with pytest.raises(ValueError, match="selection"):
        MCTSSettings(selection="ucb2")
    with pytest.raises(ValueError, match="max_depth"):
        MCTSSettings(max_depth=0)
    with pytest.raises(ValueError, match="Budget needs"):
        Budget()


def test_prior_that_needs_the_belief_gets_the_root_belief():
    seen = []

    class BeliefPrior(ActionPrior):
        needs_belief = True

        def probabilities(self, s, actions, belief, depth):
            seen.append(belief)
            return [1.0 / len(actions)] * len(actions)

    tiger = make_tiger()
    b = tiger_prior(tiger)
    MCTS(tiger, max_depth=3, selection="puct", prior=BeliefPrior()).plan(0, b, 50)
    assert seen[0] is b and all(x is not None for x in seen)


def test_plug_ins_outside_the_contract_are_refused_by_name():
    """The engines call every hook directly (hybridsa/planners/search/plugins.py): an object that does not subclass the
    contract is refused at construction, naming the class to subclass, not in the middle of a search."""

    class DuckPrior:
        def probabilities(self, s, actions, belief, depth):
            return [1.0 / len(actions)] * len(actions)

    class DuckLeaf:
        def evaluate(self, s, x, depth_left, rng):
            return 0.0

    tiger = make_tiger()
    with pytest.raises(TypeError, match="DuckPrior must subclass hybridsa.planners.search.plugins.ActionPrior"):
        MCTS(tiger, max_depth=3, selection="puct", prior=DuckPrior())
    with pytest.raises(TypeError, match="DuckLeaf must subclass hybridsa.planners.search.plugins.LeafEvaluator"):
        MCTS(tiger, max_depth=3, evaluator=DuckLeaf())


def test_a_subclass_that_changes_evaluate_does_not_inherit_the_compiled_twin():
    """The compiled twin is what a plug-in declares (``lower``): a subclass of ValueTable with its own ``evaluate``
    does not lower as a ValueTable, so backend=auto runs it on the Python engine."""
    from hybridsa.planners.search.compiled import can_compile

    class Shifted(ValueTable):
        def evaluate(self, s, x, depth_left, rng):
            return super().evaluate(s, x, depth_left, rng) + 1.0

    tiger = make_tiger()
    V = np.zeros((tiger.num_states, tiger.num_hidden))
    assert can_compile(tiger, ValueTable(V)) and not can_compile(tiger, Shifted(V))


def test_tree_keep_subtree_renumbers_and_drops_the_rest():
    from hybridsa.planners.search.tree import Tree

    t = Tree()
    r = t.add("s0", (0, 1), (None, None, "s0", None), belief="b0")
    a = t.add("s1", (0,), (r, 0, "s1", "o1"))
    t.children[r][0] = {"o1": a}
    b = t.add("s2", (0,), (r, 1, "s2", "o2"))
    t.children[r][1] = {"o2": b}
    c = t.add("s3", (0,), (b, 0, "s3", "o3"))
    t.children[b][0] = {"o3": c}
    t.visits[:] = [9, 4, 5, 2]
    t.root = r
    assert t.child(r, 1, "o2") == b and t.child(r, 1, "zz") is None and t.child(r, 7, "o2") is None
    t.keep_subtree(b)
    assert len(t) == 2 and t.root == 0 and t.state == ["s2", "s3"] and t.visits == [5, 2]
    assert t.children[0][0] == {"o3": 1} and t.origin[1][0] == 0 and t.belief == [None, None]


@pytest.mark.parametrize("name", ["ucb1", "puct"])
def test_selection_plugins(name):
    from hybridsa.planners.search.selection import SELECTIONS

    select = SELECTIONS[name]
    if name == "ucb1":
        assert select([3, 0, 2], [1.0, 0.0, 5.0], 5, None, 1.0) == 1  # an untried edge first
        assert select([10, 10], [1.0, 0.9], 20, None, 0.0) == 0  # c = 0: greedy
        assert select([100, 1], [1.0, 0.9], 101, None, 1.0) == 1  # the rarely tried one
    else:
        assert select([0, 0], [0.0, 0.0], 0, [0.2, 0.8], 1.0) == 1  # the prior decides at first
        assert select([50, 1], [1.0, 0.0], 51, [0.5, 0.5], 0.1) == 0
