"""Hypothesis fuzzing of model validation: invalid models are refused by name, valid ones accepted."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from hybridsa.beliefs.bernstein import BernsteinPoly
from hybridsa.models.hppmdp import HPPMDP
from hybridsa.models.mdp import TabularMDP
from hybridsa.models.pomdp import TabularPOMDP
from hybridsa.types import ModelError

FAST = settings(max_examples=60, deadline=None)


@st.composite
def stochastic(draw, shape):
    raw = draw(arrays(np.float64, shape, elements=st.floats(0.0, 1.0)))
    raw[..., 0] += 1e-3  # no all-zero rows
    return raw / raw.sum(axis=-1, keepdims=True)


@FAST
@given(st.integers(1, 4), st.integers(1, 3), st.data())
def test_valid_tabular_mdps_are_accepted(S, A, data):
    T = data.draw(stochastic((S, A, S)))
    mdp = TabularMDP(T, np.zeros((S, A)), discount=0.9)
    assert mdp.num_states == S


@FAST
@given(st.integers(1, 4), st.integers(1, 3), st.data(), st.sampled_from(["scale", "negative", "nan", "big"]))
def test_invalid_tabular_mdps_are_refused_by_name(S, A, data, fault):
    T = data.draw(stochastic((S, A, S)))
    s, a = data.draw(st.integers(0, S - 1)), data.draw(st.integers(0, A - 1))
    if fault == "scale":
        T[s, a] *= 0.5  # entries stay in [0, 1]; the row sums to 0.5
        pattern = rf"s={s}, a={a}\) sums to .*off by -0\.5"
    elif fault == "negative":
        T[s, a, 0] = -0.25
        pattern = r"not a probability"
    elif fault == "nan":
        T[s, a, 0] = np.nan
        pattern = r"not finite"
    else:
        T[s, a, 0] = 2.0
        pattern = r"not a probability"
    with pytest.raises(ModelError, match=pattern):
        TabularMDP(T, np.zeros((S, A)))


@FAST
@given(st.integers(1, 3), st.integers(1, 3), st.integers(1, 2), st.data())
def test_pomdp_observation_faults_are_named(S, X, A, data):
    T = data.draw(stochastic((S, X, A, S * X))).reshape(S, X, A, S, X)
    O = data.draw(stochastic((A, S, X, 2)))
    TabularPOMDP(T, np.zeros((S, X, A)), O)
    a, s2, x2 = (data.draw(st.integers(0, n - 1)) for n in (A, S, X))
    O[a, s2, x2] = [0.7, 0.7]
    with pytest.raises(ModelError, match=rf"O row \(a={a}, s'={s2}, x'={x2}\)"):
        TabularPOMDP(T, np.zeros((S, X, A)), O)


@FAST
@given(st.floats(0.0, 1.0), st.floats(-1.0, 1.0), st.floats(-0.5, 0.5))
def test_hppmdp_linear_rows(c0, c1, shift):
    """A linear success probability c0 + c1 θ with its complement, perturbed by ``shift``."""
    p = BernsteinPoly.linear(c0, [c1], "box")
    q = BernsteinPoly.linear(1.0 - c0 + shift, [-c1], "box")
    rows = {(0, 0): {1: p, 2: q}}
    in_range = 0.0 <= c0 <= 1.0 and 0.0 <= c0 + c1 <= 1.0
    if in_range and abs(shift) <= 1e-12:
        HPPMDP(3, 1, rows, rewards=np.zeros((3, 1)), dim=1)
    elif abs(shift) > 1e-9 or not (-1e-9 <= c0 <= 1 + 1e-9 and -1e-9 <= c0 + c1 <= 1 + 1e-9):
        with pytest.raises(ModelError, match=r"\(0, 0\)"):
            HPPMDP(3, 1, rows, rewards=np.zeros((3, 1)), dim=1)
