"""SeaGrid analytic fields: two-cell pushes, shoals, the strait field and its θ-dependent route."""

from __future__ import annotations

import numpy as np
import pytest

from hybridsa.beliefs.bernstein import FactoredPoly
from hybridsa.domains import seagrid_fields
from hybridsa.domains.seagrid import NORTH, SeaGrid, make_seagrid_field_problem, make_seagrid_problem, push_cells
from hybridsa.planners.theta_baselines import optimal_table
from hybridsa.types import ModelError


def test_push_cells():
    assert [push_cells(c) for c in (0.0, 0.3, 1.0, -1.0, 1.2, -1.6, 2.0)] == [1, 1, 1, 1, 2, 2, 2]


def test_two_cell_jet_reverses_a_move_by_hand():
    # 1 x 5 column, v = -1.6 at (0, 2): north succeeds with 1 - 0.8 θv and ends one cell SOUTH
    # (moved +1, pushed -2) with 0.8 θv.
    v = np.zeros((5, 1))
    v[2, 0] = -1.6
    g = SeaGrid(np.zeros((5, 1)), v, np.zeros((5, 1), bool), start=(0, 0), goal=(0, 4), max_push_cells=2)
    row = g.outcome_polys(0, 2, NORTH)
    assert set(row) == {g.cell_id(0, 3), g.cell_id(0, 1)}
    for tv in (0.0, 0.3, 1.0):
        th = np.array([0.5, tv])
        assert float(row[g.cell_id(0, 1)](th)) == pytest.approx(0.8 * tv)
        assert float(row[g.cell_id(0, 3)](th)) == pytest.approx(1 - 0.8 * tv)
    assert isinstance(row[g.cell_id(0, 1)], FactoredPoly)


def test_jet_faster_than_allowed_is_named():
    v = np.zeros((3, 3))
    v[1, 2] = 2.5
    with pytest.raises(ModelError, match=r"v\[y=1, x=2\].*<= 2"):
        SeaGrid(np.zeros((3, 3)), v, np.zeros((3, 3), bool), start=(0, 0), goal=(2, 2), max_push_cells=2)


def test_shoal_is_absorbing_with_the_failure_cost():
    # 3 x 1 row: start (0, 0), shoal (1, 0) east of it, goal (2, 0).  East from the start grounds.
    shoal = np.zeros((1, 3), bool)
    shoal[0, 1] = True
    g = SeaGrid(
        np.zeros((1, 3)),
        np.zeros((1, 3)),
        np.zeros((1, 3), bool),
        start=(0, 0),
        goal=(2, 0),
        shoal=shoal,
        failure_cost=40.0,
    )
    m = g.model(degree_cap=None)
    assert m.is_terminal(1) and m.info["failure_states"] == [1]
    assert m.outcome_rewards[(0, 1, 1)] == -40.0
    mdp = m.mdp_at([0.5, 0.5])
    assert mdp.R[0, 1] == pytest.approx(-41.0)  # the step and the grounding
    with pytest.raises(ModelError, match="both land and shoal"):
        SeaGrid(np.zeros((1, 3)), np.zeros((1, 3)), shoal, start=(0, 0), goal=(2, 0), shoal=shoal)
    with pytest.raises(ModelError, match="start"):
        SeaGrid(np.zeros((1, 3)), np.zeros((1, 3)), np.zeros((1, 3), bool), start=(1, 0), goal=(2, 0), shoal=shoal)


def test_gyre_field_is_todays_seagrid():
    a, b = make_seagrid_problem().model, make_seagrid_field_problem("gyre").model
    for th in ([0.2, 0.7], [0.9, 0.1]):
        assert np.allclose(a.mdp_at(th).T, b.mdp_at(th).T)
    assert not b.info["failure_states"]
    with pytest.raises(ModelError, match="takes no parameters"):
        seagrid_fields.make_field("gyre", V0=1.0)
    with pytest.raises(ModelError, match="unknown SeaGrid field"):
        seagrid_fields.make_field("maelstrom")


def test_strait_field_geometry_and_speeds():
    f = seagrid_fields.strait()
    assert f["u"].shape == (13, 17)
    sh = f["shoal"]
    assert sh[6].sum() == 17 - 1 - 3  # reef row minus the western passage (x = 0) and the strait (7..9)
    assert not sh[6, 0] and not sh[6, 7:10].any() and sh[6, 1] and sh[6, 10]
    # the jet's peak sits on the reef row in the strait: v(8, 6) = -V0 (+ nothing else there)
    assert f["v"][6, 8] == pytest.approx(-2.0)
    assert np.abs(f["v"]).max() <= 2.0 and np.abs(f["u"]).max() <= 1.0
    assert np.abs(f["v"][5:8, 8]).max() > 1.0  # faster than the glider in the strait
    with pytest.raises(ModelError, match="V0"):
        seagrid_fields.strait(V0=2.5)


def _visits(problem, theta):
    """Expected visits per cell under the clairvoyant policy at θ."""
    m, H, s0 = problem.model, problem.max_steps, problem.initial_state
    mdp, tab = m.mdp_at(theta), optimal_table(m, theta, H)
    idx = np.arange(m.num_states)
    d, occ = np.zeros(m.num_states), np.zeros(m.num_states)
    d[s0] = 1.0
    for k in range(H):
        occ += d
        d = d @ mdp.T[idx, tab[H - 1 - k]]
        d[mdp.terminal] = 0.0
    return occ.reshape(13, 17)


def test_strait_route_flips_with_theta_v():
    p = make_seagrid_field_problem("strait")
    calm, strong = _visits(p, [0.5, 0.05]), _visits(p, [0.5, 0.95])
    # weak push: through the strait (x 7..9 on the reef row); strong: round the west end (x = 0)
    assert calm[6, 7:10].sum() > 0.9 and calm[6, 0] < 0.1
    assert strong[6, 0] > 0.9 and strong[6, 7:10].sum() < 0.1


@pytest.mark.slow
def test_strait_value_of_learning_at_least_20_percent():
    from hybridsa.planners.theta_baselines import value_of_learning

    r = value_of_learning(make_seagrid_field_problem("strait"), 60, 24, np.random.default_rng(0))
    assert min(v["ratio"] for v in r["value_of_learning"].values()) >= 0.2


def test_goal_distance_heuristic_does_not_aim_at_shoals():
    from hybridsa.planners.goal_distance import support_distances

    # 3 x 2: start (0, 0), shoal (1, 0), goal (2, 0); the way round is north, east, east, south.
    shoal = np.zeros((2, 3), bool)
    shoal[0, 1] = True
    g = SeaGrid(np.zeros((2, 3)), np.zeros((2, 3)), np.zeros((2, 3), bool), start=(0, 0), goal=(2, 0), shoal=shoal)
    d = support_distances(g.model(degree_cap=None))
    assert d[g.cell_id(0, 0)] == 4.0 and d[g.cell_id(1, 0)] == np.inf and d[g.cell_id(2, 0)] == 0.0
