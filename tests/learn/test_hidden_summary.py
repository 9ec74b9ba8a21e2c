"""features.categorical=summary: a net reads the model's linear summary of a categorical belief (RockSample: each
rock's probability of being good and unsampled) in the encoder, and the compiled kernel, which builds the X
probabilities, gives the same net outputs through the summary folded into the first layer."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from hybridsa.domains.rocksample import make_rocksample_problem
from hybridsa.domains.tiger import make_tiger_problem
from hybridsa.learn.features import FeatureEncoder, FeatureSpec
from hybridsa.learn.guide import Guide
from hybridsa.learn.guided import lower_guide
from hybridsa.learn.nets import BeliefNet, NetConfig, NumpyNet
from hybridsa.planners.search.compiled.net import build_features, forward
from hybridsa.planners.search.compiled.planner import lowered_of

RS = make_rocksample_problem(5, 3, max_steps=20)


def _belief_after_checks():
    """The prior after checking rock 0 twice and rock 2 once from the start cell (readings good, good, bad)."""
    m, s, b = RS.model, RS.initial_state, RS.prior
    for a, o in ((5, 1), (5, 1), (7, 2)):  # checkI = 5 + I; signal GOOD = 1, BAD = 2 (o = s * 3 + signal)
        b = b.update(s, a, s, s * 3 + o)
    return m, s, b


def test_the_summary_is_each_rocks_marginal():
    m, s, b = _belief_after_checks()
    enc = FeatureEncoder(m, RS.prior, FeatureSpec(max_togo=20, categorical="summary"), s)
    assert enc.belief_size == m.k
    x = np.arange(m.num_hidden)
    want = [b.probs[(x >> i) & 1 == 1].sum() for i in range(m.k)]
    np.testing.assert_allclose(enc.belief_part(b), want, rtol=0, atol=1e-12)
    assert want[0] > 0.5 > want[2]  # two good readings of rock 0, one bad of rock 2
    assert enc.size == enc.state_size + m.k + 2 + 20


def test_a_model_without_a_summary_is_refused_by_name():
    tiger = make_tiger_problem()
    with pytest.raises(TypeError, match="TabularPOMDP has no hidden_summary"):
        FeatureEncoder(tiger.model, tiger.prior, FeatureSpec(categorical="summary"))
    with pytest.raises(ValueError, match="categorical"):
        FeatureSpec(categorical="marginals")


@pytest.mark.parametrize("perturb", [False, True])
def test_the_kernel_folds_the_summary_into_the_first_layer(perturb):
    m, s, b = _belief_after_checks()
    enc = FeatureEncoder(m, RS.prior, FeatureSpec(max_togo=20, categorical="summary"), s)
    torch.manual_seed(0)
    guide = Guide(NumpyNet(BeliefNet(enc.size, m.num_actions, NetConfig(16, 2, "relu"))), enc)
    low, feats = lower_guide(guide, lowered_of(m))
    if perturb:  # a kernel that fed the probabilities to unfolded weights would differ: the control
        low = low._replace(W1=low.W1 * (1 + 1e-3 * np.arange(low.W1.shape[0]))[:, None])
    f = np.empty(feats.state_table.shape[1] + m.num_hidden + 2 + feats.max_togo)
    build_features(feats.state_table, feats.max_togo, s, b.probs, 7, f)
    v, logits = forward(low, f)
    v_np, l_np = guide.net(enc(s, b, 7))
    same = abs(v - v_np) < 1e-9 and np.allclose(logits, l_np, rtol=0, atol=1e-9)
    assert same != perturb


def test_a_net_of_another_width_is_refused_with_or_without_a_summary():
    tiger = make_tiger_problem()
    enc = FeatureEncoder(tiger.model, tiger.prior, FeatureSpec(max_togo=6), tiger.initial_state)
    guide = Guide(NumpyNet(BeliefNet(enc.size, 3, NetConfig(8, 1, "relu"))), enc)
    with pytest.raises(TypeError, match="width 8"):  # Tiger's 2 probabilities against RockSample(5,3)'s 8
        lower_guide(guide, lowered_of(RS.model))
    m = RS.model
    enc = FeatureEncoder(m, RS.prior, FeatureSpec(max_togo=20, categorical="summary"), RS.initial_state)
    guide = Guide(NumpyNet(BeliefNet(enc.size, m.num_actions, NetConfig(8, 1, "relu"))), enc)
    big = make_rocksample_problem(5, 4, max_steps=20)  # 16 masks: the summary was built for 8
    with pytest.raises(TypeError, match="width 16"):
        lower_guide(guide, lowered_of(big.model))


def test_a_summary_of_the_wrong_shape_or_for_a_non_categorical_prior_is_refused():
    from hybridsa.domains.rocksample import RockSample

    class Short(RockSample):  # a summary with one row too few
        def hidden_summary(self):
            return super().hidden_summary()[:-1]

    short = Short(5, RS.model.rocks)
    with pytest.raises(ValueError, match=r"Short.hidden_summary\(\) has shape \(7, 3\), expected \(8, F\)"):
        FeatureEncoder(short, RS.prior, FeatureSpec(categorical="summary"), RS.initial_state)
    from hybridsa.domains.seagrid import make_seagrid_problem

    sea = make_seagrid_problem()
    with pytest.raises(TypeError, match="needs a CategoricalBelief, the prior is a PolynomialBelief"):
        FeatureEncoder(sea.model, sea.prior, FeatureSpec(categorical="summary"), sea.initial_state)
