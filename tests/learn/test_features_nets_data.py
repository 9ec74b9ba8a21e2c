"""Features (fixed length per belief type), nets (shapes, masks, numpy == torch), buffer round-trip."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from hybridsa.beliefs import DirichletCounts, PolynomialBelief, WeightedParticles
from hybridsa.beliefs.bernstein import BernsteinPoly as BP
from hybridsa.domains.tiger import make_tiger_problem
from hybridsa.learn.data import exact_targets, greedy_distribution, make_buffer, search_targets, split_heldout, targets
from hybridsa.learn.features import FeatureEncoder, FeatureSpec, belief_features
from hybridsa.learn.nets import NEG, BeliefNet, NetConfig, NumpyNet, masked_softmax


class _Model:
    """A stand-in model with 3 integer states and 2 actions (the encoder needs only this)."""

    num_states, num_actions = 3, 2


def box_lik(s, a, s2, o):
    p = BP.linear(0.2, [0.6, 0.0], "box")
    return p if s2 == 1 else 1.0 - p


def test_tiger_features_hand_computed():
    p = make_tiger_problem()
    enc = FeatureEncoder(p.model, p.prior, FeatureSpec(max_togo=4))
    f = enc(0, p.prior.update(0, 0, 0, 0), 3)
    # [one-hot s (1), b = (0.85, 0.15), togo 3/4, one-hot(3) of 5]
    np.testing.assert_allclose(f, [1.0, 0.85, 0.15, 0.75, 0, 0, 0, 1, 0])
    assert enc.size == 9
    np.testing.assert_allclose(enc(0, p.prior, 40)[-5:], [0, 0, 0, 0, 1])  # capped at max_togo


@pytest.mark.parametrize("kind", ["polynomial", "particles", "dirichlet"])
def test_features_fixed_length_per_belief_type(kind):
    if kind == "polynomial":
        b = PolynomialBelief("box", 2, likelihood=box_lik)
        spec = FeatureSpec(poly_degree=3)
        width = 16 + 2 + 2  # (3+1)^2 joint weights + mean (2) + var (2)
    elif kind == "particles":
        rng = np.random.default_rng(0)
        b = WeightedParticles(lambda s, a, s2, o, th: th[:, 0] if s2 == 1 else 1 - th[:, 0], rng.random((50, 2)))
        spec = FeatureSpec(quantiles=[0.25, 0.75])
        width = (2 + 2) * 2 + 1  # mean, std, 2 quantiles per dim, ESS fraction
    else:
        b = DirichletCounts({(0, 0): [1, 2], (0, 1): [0, 1, 2]})
        spec = FeatureSpec()
        width = 5 + 2  # means of all row entries + log totals per row
    enc = FeatureEncoder(_Model(), b, spec)
    assert enc.belief_size == width and enc.size == 3 + width + 2 + spec.max_togo
    seq = [b]
    for _ in range(6):  # degrees grow (polynomial), weights skew (particles), counts add (Dirichlet)
        seq.append(seq[-1].update(0, 1, 1))
    fs = np.stack([enc(0, x, 5) for x in seq])
    assert fs.shape == (7, enc.size) and np.all(np.isfinite(fs))
    assert not np.allclose(fs[0], fs[-1])  # the update shows in the features


def test_polynomial_weights_are_normalised_and_mean_matches():
    b = PolynomialBelief("box", 2, likelihood=box_lik).update(0, 0, 1).update(0, 0, 1)
    f = belief_features(b, FeatureSpec(poly_degree=4))
    assert f[:25].sum() == pytest.approx(1.0)
    np.testing.assert_allclose(f[25:27], b.mean())


def test_feature_width_mismatch_names_both():
    p = make_tiger_problem()
    enc = FeatureEncoder(p.model, p.prior)
    other = DirichletCounts({(0, 0): [1, 2]})
    with pytest.raises(ValueError, match="width 3.*CategoricalBelief of width 2"):
        enc(0, other, 1)


def test_net_shapes_masks_and_numpy_forward():
    torch.manual_seed(0)
    net = BeliefNet(7, 3, NetConfig(hidden=16, layers=2))
    x = torch.randn(5, 7)
    mask = torch.tensor([[True, False, True]] * 5)
    v, logits = net(x, mask)
    assert v.shape == (5,) and logits.shape == (5, 3)
    assert torch.all(logits[:, 1] == NEG)
    probs = torch.softmax(logits, -1)
    assert torch.all(probs[:, 1] == 0) and torch.allclose(probs.sum(-1), torch.ones(5))
    net.set_value_normalisation(torch.tensor([10.0, 20.0, 30.0]))
    assert float(net.value_loc) == 20.0 and float(net.value_scale) == pytest.approx(10.0)
    npn = NumpyNet(net)
    with torch.no_grad():
        tv, tl = net.value(x), net(x)[1]
    for i in range(5):
        nv, nl = npn(x[i].double().numpy())
        assert nv == pytest.approx(float(tv[i]), abs=1e-5)
        np.testing.assert_allclose(nl, tl[i].numpy(), atol=1e-5)
    bv, _bl = npn.batch(x.numpy())
    np.testing.assert_allclose(bv, tv.numpy(), atol=1e-5)
    np.testing.assert_allclose(masked_softmax(np.array([0.0, 5.0, np.log(3.0)]), [0, 2]), [0.25, 0.75])
    with pytest.raises(ValueError, match="activation"):
        NetConfig(activation="gelu")


def test_greedy_distribution_splits_ties_and_ignores_illegal():
    q = np.array([1.0, 3.0, 3.0, 9.0])
    np.testing.assert_allclose(greedy_distribution(q, np.array([True, True, True, False])), [0, 0.5, 0.5, 0])


def test_exact_targets_match_solver_and_buffer_round_trip():
    p = make_tiger_problem(max_steps=4)
    enc = FeatureEncoder(p.model, p.prior, FeatureSpec(max_togo=8))
    td, solver = exact_targets(p, enc)
    assert td.batch_size[0] == len(list(solver.table()))
    assert float(td["value"][0]) == pytest.approx(solver.value, abs=1e-5)  # the root comes first
    assert torch.allclose(td["policy"].sum(-1), torch.ones(td.batch_size[0]))
    train, held = split_heldout(td, 0.25, np.random.default_rng(0))
    assert (
        held.batch_size[0] == round(0.25 * td.batch_size[0])
        and train.batch_size[0] + held.batch_size[0] == td.batch_size[0]
    )
    rb = make_buffer(64, 8)
    rb.extend(train)
    state = rb.state_dict()
    rb2 = make_buffer(64, 8)
    rb2.load_state_dict(state)
    assert len(rb2) == len(rb)
    assert torch.equal(rb2[: len(rb2)]["features"], rb[: len(rb)]["features"])
    rb.extend(held)
    rb2.extend(held)  # the write cursor came back too
    assert torch.equal(rb2[: len(rb2)]["value"], rb[: len(rb)]["value"])
    assert rb2.sample()["features"].shape == (8, enc.size)


def test_search_targets_visits_and_value_choice():
    rows = [
        {
            "features": np.zeros(2),
            "root_value": 1.0,
            "return_to_go": 3.0,
            "visits": np.array([2, 6, 0]),
            "mask": np.array([True, True, False]),
        },
        {
            "features": np.ones(2),
            "root_value": float("nan"),
            "return_to_go": -1.0,
            "visits": np.zeros(3),
            "mask": np.array([True, True, False]),
        },
    ]
    td = search_targets(rows, "mix")
    np.testing.assert_allclose(td["value"].numpy(), [2.0, -1.0])  # NaN root falls back to the return
    np.testing.assert_allclose(td["policy"].numpy(), [[0.25, 0.75, 0], [0.5, 0.5, 0]])
    assert search_targets([], "root") is None
    with pytest.raises(ValueError, match="value_target"):
        search_targets(rows, "best")
    assert targets(np.zeros((0, 2)), [], np.zeros((0, 3)), np.zeros((0, 3))).batch_size[0] == 0
