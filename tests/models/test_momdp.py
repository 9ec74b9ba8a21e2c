"""SO-SAS builder: eq. 1, 3, 5 by hand on a two-state toy, validation messages, compilation."""

import numpy as np
import pytest

from hybridsa.beliefs.categorical import CategoricalBelief
from hybridsa.models.momdp import SOSAS, Operator, Recording, StateSpace, frequency_model
from hybridsa.planners.search.mcts import MCTS
from hybridsa.types import ModelError
from tests.contracts import check_belief, check_planner


def toy(p_good=0.9, p_bad=0.3, p_auto=0.6, q=0.25, recover=0.0):
    # One task: state "todo" -> "done" (absorbing); reward -1 per attempt.
    space = StateSpace({"task": ("todo", "done")})
    mc = lambda p: np.array([[1 - p, p], [0.0, 1.0]])
    human = Operator(
        "human",
        ("good", "bad"),
        np.stack([mc(p_good), mc(p_bad)]),
        active=np.array([[1 - q, q], [0.0, 1.0]]),
        dormant=np.array([[1.0, 0.0], [recover, 1 - recover]]),
        human=True,
    )
    auto = Operator("auto", ("one",), mc(p_auto)[None])
    R = np.array([[-1.0, -1.0], [0.0, 0.0]])
    return SOSAS(
        space,
        [human, auto],
        R,
        ("todo",),
        prior=[np.array([0.5, 0.5]), np.array([1.0])],
        terminal=np.array([False, True]),
    )


def test_state_space_round_trip_and_labels():
    sp = StateSpace({"node": ("W1", "W2"), "GP1": (0, 1), "GP2": (0, 1)})
    assert len(sp) == 8
    assert [sp.decode(sp.encode(s)) for s in sp] == list(sp)
    assert sp.encode(("W2", 0, 1)) == 5
    assert sp.label(5) == "(node=W2, GP1=0, GP2=1)"
    with pytest.raises(ModelError, match="GP1"):
        sp.encode(("W1", 2, 0))


def test_eq3_transition_by_hand():
    m = toy(recover=0.2)
    T = m.transition()  # (S, X, A, S, X); X = human profile (auto has one)
    assert T.shape == (2, 2, 2, 2, 2)
    # Human in control, good: success 0.9, then fatigue 0.25 (eq. 1 = product).
    np.testing.assert_allclose(T[0, 0, 0], [[0.1 * 0.75, 0.1 * 0.25], [0.9 * 0.75, 0.9 * 0.25]])
    # Auto in control: env 0.6; the dormant human (bad) recovers with 0.2 (eq. 3's dormant product).
    np.testing.assert_allclose(T[0, 1, 1], [[0.4 * 0.2, 0.4 * 0.8], [0.6 * 0.2, 0.6 * 0.8]])
    # Terminal "done" is absorbing for everything.
    np.testing.assert_allclose(T[1, 1, 0], [[0, 0], [0, 1]])
    R = m.reward_table(T)
    np.testing.assert_allclose(R[0], -1.0)
    np.testing.assert_allclose(R[1], 0.0)


def test_joint_profiles_of_two_multi_profile_operators():
    space = StateSpace({"s": (0, 1)})
    eye = np.eye(2)
    a = Operator("a", ("x", "y"), np.stack([eye, eye]), active=[[0.5, 0.5], [0, 1]])
    b = Operator("b", ("u", "v", "w"), np.stack([eye] * 3))
    m = SOSAS(space, [a, b], np.zeros((2, 2)), (0,), prior=[[1.0, 0.0], [0.2, 0.3, 0.5]])
    assert m.num_hidden == 6 and m.joint(4) == (1, 1) and m.joint_index((1, 1)) == 4
    np.testing.assert_allclose(m.prior, [0.2, 0.3, 0.5, 0, 0, 0])
    H = m.profile_transition()
    # Action 0 (a active): a goes x->y w.p. 0.5, b stays (identity dormant).
    np.testing.assert_allclose(H[0, 0, m.joint_index((0, 2))], [0, 0, 0.5, 0, 0, 0.5])
    assert m.hidden_names()[4] == "y,v"


def test_malformed_profile_model_names_operator_profile_and_state():
    space = StateSpace({"task": ("todo", "done")})
    bad = np.stack([np.array([[0.5, 0.4], [0.0, 1.0]]), np.eye(2)])
    with pytest.raises(ModelError, match=r"operator 'human', profile 'tired', state \(task=todo\).*0\.9"):
        SOSAS(space, [Operator("human", ("alert", "tired"), bad[::-1])], np.zeros((2, 2)), ("todo",), prior=[1.0, 0.0])
    with pytest.raises(ModelError, match="operator 'h', dormant model, profile 'b'"):
        SOSAS(
            space,
            [Operator("h", ("a", "b"), np.stack([np.eye(2)] * 2), dormant=[[1, 0], [0.5, 0.6]])],
            np.zeros((2, 2)),
            ("todo",),
            prior=[1.0, 0.0],
        )
    with pytest.raises(ModelError, match="operator 'h', active model, state \\(task=done\\), profile 'a'"):
        SOSAS(
            space,
            [
                Operator(
                    "h",
                    ("a", "b"),
                    np.stack([np.eye(2)] * 2),
                    active=np.array([[[1, 0], [0, 1]], [[0.7, 0.7], [0, 1]]]),
                )
            ],
            np.zeros((2, 2)),
            ("todo",),
            prior=[1.0, 0.0],
        )
    with pytest.raises(ModelError, match="shape"):
        SOSAS(space, [Operator("h", ("a",), np.eye(3)[None])], np.zeros((2, 2)), ("todo",), prior=[1.0])


def test_compiled_belief_update_is_bayes_with_fatigue():
    m = toy().compile()
    b = m.prior_belief()
    check_belief(b, (0, 0, 0))
    # Human fails: P(fail | good) = 0.1, P(fail | bad) = 0.7; then good -> bad w.p. 0.25.
    post = b.update(0, 0, 0)
    good = 0.5 * 0.1 * 0.75
    bad = 0.5 * 0.1 * 0.25 + 0.5 * 0.7
    np.testing.assert_allclose(post.probs, [good / (good + bad), bad / (good + bad)])
    assert post.log_evidence == pytest.approx(np.log(0.5 * 0.1 + 0.5 * 0.7))


def test_pomcp_on_compiled_sosas_passes_contract_and_prefers_auto_when_human_is_likely_bad():
    m = toy().compile()
    belief = CategoricalBelief([0.1, 0.9], m)
    res = check_planner(MCTS(m, max_depth=20, exploration=2.0), 0, belief, m, simulations=300)
    # Expected attempts: auto 1/0.6 = 1.67; human ~ 1/(0.1*0.9 + 0.9*0.3) > 2.7.
    res = MCTS(m, max_depth=20, exploration=2.0, seed=1).plan(0, belief, 3000)
    assert res.action == 1


def test_frequency_model_with_fallback():
    rec = Recording([(0, 1), (0, 1), (0, 0), (1, 2)], games=2)
    C = rec.counts(3)
    fb = np.tile([0.0, 0.0, 1.0], (3, 1))
    P = frequency_model(C, fb)
    np.testing.assert_allclose(P, [[1 / 3, 2 / 3, 0], [0, 0, 1], [0, 0, 1]])
