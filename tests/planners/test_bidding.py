import random

import numpy as np
import pytest

from hybridsa.beliefs.bernstein import BernsteinPoly
from hybridsa.domains.sequential_tasks import make_sequential_problem
from hybridsa.models.multirobot import JointSAModel, RobotSA
from hybridsa.planners.search.bidding import BiddingPlanner, BiddingSettings, BonusModel, make_bidding_planner
from hybridsa.planners.search.mcts import MCTSSettings
from hybridsa.types import Budget
from tests.contracts import check_planner


def one_task(p_robot, h0, h1, reward=1.0):
    h = BernsteinPoly.linear(h0, [h1])
    rows = {(0, 0): {1: p_robot, 2: 1 - p_robot}, (0, 1): {1: h, 2: 1 - h}}
    out = {(0, a, 1): reward for a in (0, 1)} | {(0, a, 2): -reward for a in (0, 1)}
    return RobotSA(3, 1, rows, {(0, 0): 0.0, (0, 1): 0.0}, out)


def test_variance_bonus_matches_eq9_by_quadrature():
    # Prior U[0,1] (var 1/12); success density 2(0.1 + 0.9θ)/1.1, failure 2(0.9 - 0.9θ)/0.9.
    p = make_sequential_problem(2, 10)
    bm = BonusModel(p.model.robots[0], alpha=0.5, horizon=2)
    bm.set_root(p.prior)
    t = np.linspace(0, 1, 200001)

    def var(w):
        w = w / np.trapezoid(w, t)
        m = np.trapezoid(t * w, t)
        return np.trapezoid(t * t * w, t) - m * m

    ps = 0.55
    expected = 1 / 12 - ps * var(0.1 + 0.9 * t) - (1 - ps) * var(0.9 - 0.9 * t)
    assert bm.bonus((), 0, 1) == pytest.approx(expected, abs=1e-7)
    assert bm.bonus((), 0, 0) == 0.0  # robot actions leave the posterior unchanged


def test_bonus_model_reward_and_horizon_value():
    r = one_task(0.6, 0.1, 0.9)
    bm = BonusModel(r, alpha=0.25, horizon=1)
    bm.set_root(BonusModel(r, 0.0, 1).robot.model.exact_belief())
    st2, _, rew, done, o = bm.step(bm.root(0), [0.5], 1, random.Random(0))
    # expected env reward given θ = 0.5: 2 * 0.55 - 1 = 0.1, weighted 0.75, plus 0.25 x bonus; V = 0 at the end
    assert done and st2 == o and st2[1] == 1 and len(st2[2]) == 1
    assert rew == pytest.approx(0.75 * 0.1 + 0.25 * bm.bonus((), 0, 1))


def test_bids_pick_the_robot_that_gains_most():
    # robot 1: human 0.1 + 0.9θ (mean 0.55) vs robot 0.2 -> bid ~ 0.7; robot 2: human worse -> negative
    m = JointSAModel([one_task(0.2, 0.1, 0.9), one_task(0.9, 0.0, 1.0)])
    pl = BiddingPlanner(m, BiddingSettings(alpha=0.0, horizon=1, search=MCTSSettings(exploration=1.0)), seed=0)
    res = check_planner(pl, (0, 0), m.exact_belief(), m, simulations=4000)
    bids = dict(res.info["bids"])
    assert bids[0] == pytest.approx(2 * (0.55 - 0.2), abs=0.05)
    assert bids[1] < -0.3  # true -0.8; the losing action gets few visits, so its Q is coarse
    assert res.info["human"] == 0 and m.local_actions(res.action) == (0, (1, 0))


def test_ties_go_to_the_lowest_index_and_no_positive_bid_means_no_human():
    m = JointSAModel([one_task(0.2, 0.1, 0.9), one_task(0.2, 0.1, 0.9)])
    pl = BiddingPlanner(m, BiddingSettings(alpha=0.0, horizon=1, search=MCTSSettings(exploration=1.0)), seed=0)
    pl.bids = lambda s, b, budget, h: [
        {"robot": i, "bid": 0.3, "human": 1, "auto": 0, "q": np.array([0.0, 0.3]), "simulations": 1} for i in range(2)
    ]
    assert pl.plan((0, 0), m.exact_belief(), 10).info["human"] == 0
    pl.bids = lambda s, b, budget, h: [
        {"robot": i, "bid": -0.1, "human": 1, "auto": 0, "q": np.array([0.0, -0.1]), "simulations": 1} for i in range(2)
    ]
    assert pl.plan((0, 0), m.exact_belief(), 10).info["human"] is None


def test_alpha_one_explores_alpha_zero_exploits():
    p = make_sequential_problem(2, 10)
    s, b = p.initial_state, p.prior
    a0 = make_bidding_planner(p, 0, MCTSSettings(exploration=0.5), alpha=0.0).plan(s, b, 3000)
    a1 = make_bidding_planner(p, 0, MCTSSettings(exploration=0.5), alpha=1.0).plan(s, b, 3000)
    assert a0.info["human"] is None  # at the prior mean the robots are better: no human
    assert a1.info["human"] == 0  # pure information: robot 1's task 0.1 + 0.9θ is the most informative


def test_parallel_matches_serial():
    p = make_sequential_problem(2, 10)
    ser = make_bidding_planner(p, 3, MCTSSettings(exploration=0.5), alpha=0.5)
    par = make_bidding_planner(p, 3, MCTSSettings(exploration=0.5), alpha=0.5, parallel=True, workers=2)
    try:
        # serial: each of 2 robots gets 1/2 of the budget; 2 workers: each robot gets all of it
        r1 = ser.plan(p.initial_state, p.prior, Budget(simulations=1000))
        r2 = par.plan(p.initial_state, p.prior, Budget(simulations=500))
        assert r1.action == r2.action
        np.testing.assert_allclose(r1.info["bids"], r2.info["bids"])
    finally:
        par.close()


def test_posterior_rescue_value_keeps_a_stuck_robot_asking_for_a_poor_human():
    # One robot stuck in a fail state; the human (rescue 0.1 + 0.9θ, prior mean 0.55) has failed
    # 25 rescues there, so the posterior-mean rescue is ~0.13.  With V_i at the prior mean the bid
    # is -0.75 + 2.75 P̂/P̄ < 0 and nobody would ever free the robot; with V_i at the posterior mean
    # "help now" beats "wait, then help" by the saved wait, -0.75 + 2.75 = 2.0, whatever P̂ is.
    from hybridsa.domains.navigation import make_navigation_problem

    wide = {"P_I": [0.1, 1.0], "P_II": [0.1, 1.0], "Q_II": [0.1, 1.0]}
    p = make_navigation_problem(kind="fixed", num_robots=1, map_seed=3, human=wide)
    r = p.model.robots[0]
    f = min(r.stuck_states)
    b = p.prior
    for _ in range(25):
        b = b.condition(r.model.likelihood(f, r.num_auto, f))
    bids = {}
    for rescue in ("prior", "posterior"):
        pl = make_bidding_planner(p, 0, MCTSSettings(exploration=5.0), alpha=0.0, horizon=1, rescue_value=rescue)
        bids[rescue] = pl.bids((f,), b, Budget(simulations=3000), 1)[0]["bid"]
    assert bids["prior"] < 0
    assert bids["posterior"] == pytest.approx(2.0, abs=0.3)
    with pytest.raises(ValueError, match="rescue_value"):
        make_bidding_planner(p, 0, MCTSSettings(), rescue_value="later")


def test_factory_rejects_a_non_joint_model():
    from hybridsa.domains.tiger import make_tiger_problem

    with pytest.raises(TypeError, match="JointSAModel"):
        make_bidding_planner(make_tiger_problem(), 0, MCTSSettings())


@pytest.mark.parametrize(
    "exp",
    [
        "ch7_seq_alpha",
        "ch7_nav_fixed",
        "ch7_nav_general",
        "ch7_nav_fixed_hard",
        "ch7_nav_fixed_wide",
        "ch7_nav_general_hard",
        "ch7_nav_general_wide",
    ],
)
def test_ch7_configs_compose_and_build(exp):
    from pathlib import Path

    from hydra import compose, initialize_config_dir
    from hydra.utils import instantiate

    from hybridsa.experiments.config import register_configs
    from hybridsa.runs.build_planner import build_planner

    register_configs()
    conf = str(Path(__file__).resolve().parents[2] / "conf")
    with initialize_config_dir(version_base="1.3", config_dir=conf):
        cfg = compose("eval", overrides=[f"experiment={exp}", "domain.factory.num_robots=2"])
    problem = instantiate(cfg.domain.factory)
    for pcfg in [cfg.planner] + list(cfg.baselines.values()):
        pl = build_planner(pcfg, problem, seed=0)
        res = pl.plan(problem.initial_state, problem.prior, 200)
        assert res.action in problem.model.actions(problem.initial_state)
