"""Issue #17 particle options: BAMCP-G without reinvigoration ('keep'), counters, jitter var vs std."""

from __future__ import annotations

import numpy as np
import pytest

from hybridsa.beliefs.particles import ParticleFilter, WeightedParticles
from hybridsa.domains.grid5 import make_grid5_problem
from tests.beliefs.test_particles import coin, flat, uniform_prior


def test_keep_skips_an_impossible_observation_and_counts_it():
    b = WeightedParticles(coin, np.array([[0.2], [0.6]]), on_deprivation="keep")
    heads = b.update(0, 0, 1)  # w ∝ (0.2, 0.6) = (0.25, 0.75)
    assert heads.weights == pytest.approx([0.25, 0.75])
    kept = heads.update(0, 0, 2)  # impossible for every particle
    assert kept.weights == pytest.approx([0.25, 0.75])  # unchanged: the observation is skipped
    assert kept.particles is heads.particles  # the fixed prior draws stay (no redraw)
    assert (kept.deprivations, kept.reinvigorations) == (1, 0)
    assert kept.log_evidence == heads.log_evidence
    # later informative observations still count
    assert kept.update(0, 0, 0).weights == pytest.approx(
        [0.25 * 0.8 / (0.25 * 0.8 + 0.75 * 0.4), 0.75 * 0.4 / (0.25 * 0.8 + 0.75 * 0.4)]
    )
    assert kept.update(0, 0, 2).deprivations == 2


def test_reinvigorate_counts_a_deprivation_and_a_reinvigoration():
    b = WeightedParticles(coin, prior_sampler=uniform_prior, num_particles=5, seed=1, on_deprivation="reinvigorate")
    post = b.update(0, 0, 2)
    assert (post.deprivations, post.reinvigorations) == (1, 1)
    assert b.update(0, 0, 1).deprivations == 0


def test_filter_keep_mode_counts_and_resamples_the_old_weights():
    b = ParticleFilter(coin, np.array([[0.2], [0.6]]), seed=0, jitter_var=0.0, on_deprivation="keep")
    post = b.update(0, 0, 2)
    assert post.deprivations == 1 and post.reinvigorations == 0
    assert set(post.particles[:, 0]) <= {0.2, 0.6}


@pytest.mark.parametrize("scale, var", [("var", 0.01), ("std", 0.0001)])
def test_jitter_scale_reads_the_seeds_0_01_as_variance_or_deviation(scale, var):
    b = ParticleFilter(flat, np.full((40000, 1), 0.5), seed=4, domain=None, jitter=0.01, jitter_scale=scale)
    assert b.jitter_var == pytest.approx(var) and b.jitter_std == pytest.approx(np.sqrt(var))
    post = b.update(0, 0, 0)
    assert post.var()[0] == pytest.approx(var, rel=0.03)


def test_jitter_options_are_validated():
    with pytest.raises(ValueError, match="jitter_scale"):
        ParticleFilter(flat, np.zeros((2, 1)), seed=0, jitter=0.01, jitter_scale="sigma")
    with pytest.raises(ValueError, match="jitter must be"):
        ParticleFilter(flat, np.zeros((2, 1)), seed=0, jitter=-1.0)
    with pytest.raises(ValueError, match="on_deprivation"):
        WeightedParticles(coin, np.zeros((2, 1)), on_deprivation="ignore")


def test_model_factory_forwards_the_options():
    model = make_grid5_problem().model
    g = model.particle_belief("weighted", 10, seed=0, on_deprivation="keep")
    pf = model.particle_belief("filter", 10, seed=0, jitter=0.01, jitter_scale="std")
    assert g.on_deprivation == "keep" and pf.jitter_std == pytest.approx(0.01)
