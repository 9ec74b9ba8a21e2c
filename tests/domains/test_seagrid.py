import json

import numpy as np
import pytest

from hybridsa.beliefs.bernstein import BernsteinPoly, FactoredPoly
from hybridsa.domains import seagrid_currents
from hybridsa.domains.seagrid import DRIFT, EAST, NORTH, WEST, SeaGrid, make_seagrid_problem
from hybridsa.models.hppmdp import particle_belief
from hybridsa.planners.search.goal_distance import GoalDistance, support_distances
from hybridsa.planners.search.mcts import MCTS, MCTSSettings
from hybridsa.types import ModelError
from tests.contracts import check_belief, check_planner


@pytest.fixture(scope="module")
def problem():
    return make_seagrid_problem()


def tiny(land=None):
    """3x3 sea, a 0.3 m/s current against westward moves and 0.6 m/s north at the centre."""
    u, v = np.zeros((3, 3)), np.zeros((3, 3))
    u[1, 1], v[1, 1] = 0.3, 0.6
    return SeaGrid(u, v, np.zeros((3, 3), bool) if land is None else land, start=(1, 1), goal=(2, 2))


def test_seed_example_1_polynomials():
    g = tiny()
    row = g.outcome_polys(1, 1, WEST)
    th, tv = 0.37, 0.81
    want = {
        g.cell_id(1, 1): 0.3 * th * (1 - 0.6 * tv),  # stationary
        g.cell_id(0, 1): (1 - 0.3 * th) * (1 - 0.6 * tv),  # west
        g.cell_id(1, 2): 0.3 * th * 0.6 * tv,  # north
        g.cell_id(0, 2): (1 - 0.3 * th) * 0.6 * tv,
    }  # north-west
    assert set(row) == set(want)
    for s2, p in row.items():
        assert isinstance(p, FactoredPoly)  # a product outcome keeps the belief factored
        assert float(p(np.array([th, tv]))) == pytest.approx(want[s2])
    # drift: moved only by the currents (east with 0.3 θh, north with 0.6 θv)
    drift = g.outcome_polys(1, 1, DRIFT)
    assert float(drift[g.cell_id(2, 2)](np.array([1.0, 1.0]))) == pytest.approx(0.18)


def test_blocked_moves_merge_and_factor_when_rank_one():
    land = np.zeros((3, 3), bool)
    land[1, 0] = land[2, 0] = True  # west and north-west are land: those outcomes stay put
    g = tiny(land)
    row = g.outcome_polys(1, 1, WEST)
    stay = row[g.cell_id(1, 1)]
    # stationary + west + north-west = 1 - 0.18 θh θv: not a product, kept dense
    assert isinstance(stay, BernsteinPoly)
    np.testing.assert_allclose(stay.coeffs, [[1.0, 1.0], [1.0, 0.82]])
    land2 = np.zeros((3, 3), bool)
    land2[1, 0] = True  # only west is land: stationary + west = (1 - 0.6 θv), rank one
    g2 = tiny(land2)
    s = g2.outcome_polys(1, 1, WEST)[g2.cell_id(1, 1)]
    assert isinstance(s, FactoredPoly)
    for th, tv in ((0.2, 0.9), (1.0, 0.5)):
        assert float(s(np.array([th, tv]))) == pytest.approx(1 - 0.6 * tv)


def test_current_outside_unit_interval_is_named():
    u = np.zeros((3, 3))
    u[2, 1] = -1.2
    with pytest.raises(ModelError, match=r"u\[y=2, x=1\]"):
        SeaGrid(u, np.zeros((3, 3)), np.zeros((3, 3), bool), start=(0, 0), goal=(2, 2))


def test_committed_field_matches_the_generator():
    on_disk = json.loads(seagrid_currents.DATA.read_text())
    fresh = seagrid_currents.generate()
    for k in ("u", "v", "land", "nx", "ny"):
        assert on_disk[k] == fresh[k], k
    u, v, land = seagrid_currents.load()
    assert u.shape == (13, 17) and land.any()
    assert np.abs(u).max() <= 0.8 + 1e-9 and np.abs(v).max() <= 0.8 + 1e-9
    assert not np.any(u[land]) and not np.any(v[land])


def test_shipped_problem(problem):
    m = problem.model
    assert m.num_states == 17 * 13 and m.num_actions == 5 and problem.max_steps == 75
    assert problem.prior.groups == ((0,), (1,))
    d = support_distances(m)
    assert np.isfinite(d[problem.initial_state]) and d[problem.initial_state] >= 8
    for th in ([0.0, 0.0], [1.0, 1.0], [0.2, 0.7]):
        for s, a in list(m.rows)[:50]:
            assert sum(m.outcome_probs(s, a, th).values()) == pytest.approx(1.0)


def test_belief_stays_factored_and_capped(problem):
    m, b = problem.model, problem.prior
    rng = __import__("random").Random(0)
    s, theta = problem.initial_state, [0.8, 0.3]
    for t in range(30):
        a = [NORTH, EAST][t % 2]
        s2 = m.step(s, theta, a, rng)[0]
        b = b.update(s, a, s2)
        s = s2
        if m.is_terminal(s):
            break
    assert all(d <= 12 for d in b.degree)  # seed: degree cap 12
    assert np.all(np.isfinite(b.mean()))


def test_contracts(problem):
    m, s0 = problem.model, problem.initial_state
    s2 = next(iter(m.rows[(s0, EAST)]))
    check_belief(problem.prior, (s0, EAST, s2))
    check_belief(particle_belief(problem, "filter", 200, seed=3), (s0, EAST, s2))
    planner = MCTS(m, MCTSSettings(max_depth=40, exploration=5.0, seed=0), evaluator=GoalDistance())
    check_planner(planner, s0, problem.prior, m, simulations=1000)
