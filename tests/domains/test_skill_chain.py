import numpy as np
import pytest

from hybridsa.domains.skill_chain import HUMAN, ROBOT, make_skill_chain, make_skill_chain_problem
from hybridsa.types import ModelError
from tests.contracts import check_belief


def test_worked_example_posterior():
    m = make_skill_chain(1)
    m.rows[(0, HUMAN)]  # the human row exists for every task
    lo, hi = m.info["lo"][0], m.info["hi"][0]
    post = m.exact_belief().update(0, HUMAN, 1)
    # ∝ lo + (hi - lo) θ: mean = (lo/2 + (hi - lo)/3) / ((lo + hi)/2)
    assert post.mean()[0] == pytest.approx((lo / 2 + (hi - lo) / 3) / ((lo + hi) / 2))


def test_belief_is_factored_per_skill_and_learns_only_the_used_skill():
    p = make_skill_chain_problem(num_params=4)
    b = p.prior
    for _ in range(5):
        b = b.update(0, HUMAN, 0)  # task 0 (skill 0) failed five times
    b = b.update(0, HUMAN, 1)
    assert b.groups == ((0,), (1,), (2,), (3,))
    assert b.degree == (6, 0, 0, 0)
    assert b.mean()[0] < 0.4 and b.mean()[1:] == pytest.approx([0.5, 0.5, 0.5])
    robot = b.update(1, ROBOT, 2)  # the robot's outcome carries no information about θ
    np.testing.assert_allclose(robot.mean(), b.mean())
    check_belief(b, (1, HUMAN, 2))


def test_bad_num_params():
    with pytest.raises(ModelError, match="num_params"):
        make_skill_chain(0)


def test_known_outcome_keeps_groups_apart():
    p = make_skill_chain_problem(num_params=4)
    b = p.prior.update(0, HUMAN, 1)
    after = b.update(1, ROBOT, 2)  # θ-free: must not merge the four groups (HPPMDP._constant)
    assert after.groups == ((0,), (1,), (2,), (3,))
    robot_p = p.model.info["robot"][1]
    assert after.log_evidence - b.log_evidence == pytest.approx(np.log(robot_p))
