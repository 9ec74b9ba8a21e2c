"""SeaGrid analytic fields: two-cell pushes, shoals, the strait field and its θ-dependent route."""

from __future__ import annotations

import numpy as np
import pytest

from hybridsa.beliefs.bernstein import FactoredPoly
from hybridsa.domains import seagrid_fields
from hybridsa.domains.seagrid import NORTH, SeaGrid, make_seagrid_field_problem, make_seagrid_problem, push_cells
from hybridsa.planners.baselines.theta_baselines import optimal_table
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
    from hybridsa.planners.baselines.theta_baselines import value_of_learning

    r = value_of_learning(make_seagrid_field_problem("strait"), 60, 24, np.random.default_rng(0))
    assert min(v["ratio"] for v in r["value_of_learning"].values()) >= 0.2


def test_goal_distance_heuristic_does_not_aim_at_shoals():
    from hybridsa.planners.search.goal_distance import support_distances

    # 3 x 2: start (0, 0), shoal (1, 0), goal (2, 0); the way round is north, east, east, south.
    shoal = np.zeros((2, 3), bool)
    shoal[0, 1] = True
    g = SeaGrid(np.zeros((2, 3)), np.zeros((2, 3)), np.zeros((2, 3), bool), start=(0, 0), goal=(2, 0), shoal=shoal)
    d = support_distances(g.model(degree_cap=None))
    assert d[g.cell_id(0, 0)] == 4.0 and d[g.cell_id(1, 0)] == np.inf and d[g.cell_id(2, 0)] == 0.0


# --------------------------------------------------------------------------- the seed-like ripple field
def test_chebyshev_bernstein_is_cos_k_arccos():
    from hybridsa.beliefs.bernstein import BernsteinPoly

    th = np.linspace(0.0, 1.0, 101)
    for k in range(1, 13):
        b = seagrid_fields.chebyshev_bernstein(k)
        assert b.shape == (k + 1,) and b[0] == (-1) ** k and b[-1] == 1.0
        vals = BernsteinPoly(b, "box", 1)(th[:, None])
        assert np.allclose(vals, np.cos(k * np.arccos(2 * th - 1)), atol=1e-11)


def test_ripple_response_range_floor_and_sign():
    r = seagrid_fields.ripple_response(12, 1, amplitude=0.9, floor=0.02)
    from hybridsa.beliefs.bernstein import BernsteinPoly

    vals = BernsteinPoly(r, "box", 1)(np.linspace(0, 1, 2001)[:, None])
    assert vals.min() >= 0.9 * 0.02 - 1e-12 and vals.max() <= 0.9 * 0.98 + 1e-12
    # the extremes sit where T_12(2θ - 1) = ±1, i.e. 2θ - 1 = cos(jπ/12): 13 alternating floors and peaks
    ext = BernsteinPoly(r, "box", 1)((0.5 * (1 + np.cos(np.arange(13) * np.pi / 12)))[:, None])
    assert np.allclose(ext, np.where(np.arange(13) % 2 == 0, 0.9 * 0.98, 0.9 * 0.02), atol=1e-10)
    flipped = BernsteinPoly(seagrid_fields.ripple_response(12, -1, 0.9, 0.02), "box", 1)
    assert float(flipped(np.array([1.0]))) == pytest.approx(0.9 * 0.02)  # T_12(1) = 1: the minus sign sits at the floor
    with pytest.raises(ModelError, match="sign"):
        seagrid_fields.ripple_response(5, 0)
    with pytest.raises(ModelError, match="degrees must lie in 1..12"):
        seagrid_fields.ripple(k_centre=13)


@pytest.fixture(scope="module")
def ripple_problem():
    return make_seagrid_field_problem("ripple")


def test_ripple_rows_are_valid_probability_rows(ripple_problem):
    from hybridsa.beliefs.bernstein_ops import validate_transition_polys

    m = ripple_problem.model
    assert (m.info["nx"], m.info["ny"], ripple_problem.max_steps) == (17, 13, 75)  # the seed's grid and limit
    assert ripple_problem.timeout_is_failure and not m.info["failure_states"]
    assert m.degree_cap == 12
    validate_transition_polys(m.rows)  # sums to 1 identically, each outcome certified in [0, 1]
    rng = np.random.default_rng(0)
    # The monomial form the search and the particle likelihoods evaluate: rows sum to 1 and stay >= 0 (the
    # floor) at random θ and at the corners, despite its large coefficients at degree 12.
    thetas = np.vstack([rng.random((20, 2)), [[0, 0], [0, 1], [1, 0], [1, 1]]])
    for th in thetas:
        for s, a in list(m.rows)[::7]:
            p = m.outcome_probs(s, a, th)
            assert sum(p.values()) == pytest.approx(1.0, abs=1e-7)
            assert min(p.values()) > 0.0
    lik = m.particle_likelihood(*next((s, a, s2) for (s, a), row in m.rows.items() for s2 in row), None, thetas)
    assert np.all(lik > 0)


def test_ripple_degrees_are_as_designed(ripple_problem):
    f = seagrid_fields.ripple()
    m = ripple_problem.model
    nx = m.info["nx"]
    # channels: centre 12 and west 9 in θ_v, east 11 in θ_h, on every reef row; probes on the way north
    for y in (5, 6, 7):
        assert (f["degree_v"][y, 8], f["degree_v"][y, 2], f["degree_h"][y, 14]) == (12, 9, 11)
    assert [f["degree_h"][1, 8], f["degree_v"][2, 8], f["degree_h"][3, 8], f["degree_v"][4, 8]] == [7, 12, 10, 9]
    assert f["degree_h"].max() == f["degree_v"].max() == 12
    both = (f["degree_h"] > 0) & (f["degree_v"] > 0)
    assert not both.any()  # one current component per cell
    sea = ~f["land"]
    assert np.all((f["degree_h"] > 0) | (f["degree_v"] > 0) | ~sea)  # every sea cell has a current
    checked = 0
    for (s, a), row in m.rows.items():
        x, y = s % nx, s // nx
        for p in row.values():
            assert isinstance(p, FactoredPoly)
            # the θ-dependent factors (a constant factor, e.g. the axis without current, carries no θ)
            deg = {vars_[0]: poly.degree[0] for vars_, poly in p.factors if np.ptp(poly.coeffs) > 1e-12}
            want = {0: f["degree_h"][y, x]} if f["degree_h"][y, x] else {1: f["degree_v"][y, x]}
            # {}: both outcomes of the push end in the same cell (e.g. both moves blocked), a θ-free row
            assert deg in ({}, want), (s, a, deg, want)
            checked += bool(deg)
    assert checked > 1000


def test_ripple_is_sharp_where_the_strait_is_linear(ripple_problem):
    # Centre channel (8, 6), north: the push probability moves from its floor to its peak when θ_v moves by
    # 1/24 (T_12 between -1 and 1); on the strait the same row changes by at most |c|/K per unit θ.
    m, nx = ripple_problem.model, ripple_problem.model.info["nx"]
    s = 6 * nx + 8
    pushed = 5 * nx + 8  # one net cell south
    th0 = 0.5 * (1 + np.cos(5 * np.pi / 12))  # T_12 = -1: the channel open
    th1 = 0.5 * (1 + np.cos(6 * np.pi / 12))  # T_12 = +1: closed, 0.13 away
    lo, hi = m.outcome_probs(s, NORTH, [0.5, th0])[pushed], m.outcome_probs(s, NORTH, [0.5, th1])[pushed]
    assert lo == pytest.approx(0.9 * 0.02) and hi == pytest.approx(0.9 * 0.98)
    mid = 0.5 * (1 + np.cos(5.5 * np.pi / 12))  # half way in angle: about 0.065 from th0
    assert abs(mid - th0) < 0.07 and m.outcome_probs(s, NORTH, [0.5, mid])[pushed] == pytest.approx(0.45, abs=1e-6)
    strait = make_seagrid_field_problem("strait").model
    row = lambda th: strait.outcome_probs(s, NORTH, th)
    assert max(abs(row([0.5, 0.6])[k] - row([0.5, 0.5])[k]) for k in row([0.5, 0.5])) <= 0.1 + 1e-12


def test_ripple_route_flips_with_theta_v(ripple_problem):
    open_c = _visits(ripple_problem, [0.5, 0.5 * (1 + np.cos(5 * np.pi / 12))])
    closed_c = _visits(ripple_problem, [0.5, 0.5])
    assert open_c[6, 8] > 0.9 and open_c[6, 14] < 0.1  # through the centre channel
    assert closed_c[6, 8] < 0.1 and closed_c[6, 14] > 0.9  # round by the east channel


def test_ripple_yaml_builds_the_field():
    import pathlib

    from hydra.utils import instantiate
    from omegaconf import OmegaConf

    cfg = OmegaConf.load(pathlib.Path(__file__).resolve().parents[2] / "conf" / "domain" / "seagrid_ripple.yaml")
    p = instantiate(cfg.factory)
    assert p.name == cfg.name == "seagrid_ripple"
    assert p.model.info["field"] == seagrid_fields.ripple()["params"]


@pytest.mark.slow
def test_ripple_value_of_learning_at_least_20_percent(ripple_problem):
    from hybridsa.planners.baselines.theta_baselines import value_of_learning

    r = value_of_learning(ripple_problem, 60, 16, np.random.default_rng(0))
    assert min(v["ratio"] for v in r["value_of_learning"].values()) >= 0.2
