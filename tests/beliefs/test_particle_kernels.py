"""The compiled particle update (hybridsa/beliefs/particle_kernels.py) against the numpy reference it replaces."""

from __future__ import annotations

import numpy as np
import pytest

from hybridsa.beliefs import ParticleFilter, WeightedParticles
from hybridsa.domains.grid5 import make_grid5_problem

PROBLEM = make_grid5_problem()
MODEL = PROBLEM.model


def _histories(n: int, steps: int):
    """``n`` seeded random observed transitions ``[(s, a, s2), ...]`` of the Grid5 HP²-MDP under random actions."""
    out = []
    for seed in range(n):
        rng = np.random.default_rng(seed)
        theta = rng.random(MODEL.dim)
        s, hist = PROBLEM.initial_state, []
        for _ in range(steps):
            acts = MODEL.actions(s)
            a = int(acts[rng.integers(len(acts))])
            probs = MODEL.outcome_probs(s, a, theta)
            s2 = int(rng.choice(list(probs), p=np.array(list(probs.values())) / sum(probs.values())))
            hist.append((s, a, s2))
            s = s2
            if MODEL.terminal[s]:
                break
        out.append(hist)
    return out


def test_compiled_likelihood_equals_the_bernstein_polynomial():
    thetas = np.random.default_rng(1).random((300, MODEL.dim))
    checked = 0
    for (s, a), row in list(MODEL.rows.items())[:60]:
        for s2 in row:
            got = MODEL.particle_likelihood(s, a, s2, None, thetas)
            ref = MODEL.particle_likelihood_reference(s, a, s2, None, thetas)
            assert np.max(np.abs(got - ref)) < 1e-12
            checked += 1
    assert checked > 60


@pytest.mark.parametrize("kind", ["pf", "g"])
def test_compiled_and_python_updates_agree_on_twenty_histories(kind):
    for hist in _histories(20, 12):
        beliefs = []
        for backend in ("compiled", "python"):
            if kind == "pf":
                b = ParticleFilter(
                    MODEL.particle_likelihood_reference,
                    prior_sampler=lambda r, m: r.random((m, MODEL.dim)),
                    num_particles=200,
                    seed=7,
                    backend=backend,
                    on_deprivation="reinvigorate",
                )
            else:
                b = WeightedParticles(
                    MODEL.particle_likelihood_reference,
                    prior_sampler=lambda r, m: r.random((m, MODEL.dim)),
                    num_particles=200,
                    seed=7,
                    backend=backend,
                    on_deprivation="keep",
                )
            for s, a, s2 in hist:
                b = b.update(s, a, s2)
            beliefs.append(b)
        fast, ref = beliefs
        assert np.max(np.abs(fast.mean() - ref.mean())) < 1e-12
        assert np.max(np.abs(fast.var() - ref.var())) < 1e-12
        assert abs(fast.log_evidence - ref.log_evidence) < 1e-10


def test_a_perturbed_jitter_is_caught():
    """The control: a filter whose jitter differs slightly does not pass the same comparison."""
    hist = _histories(1, 12)[0]
    out = []
    for backend, jitter in (("compiled", 0.01), ("python", 0.0101)):
        b = ParticleFilter(
            MODEL.particle_likelihood_reference,
            prior_sampler=lambda r, m: r.random((m, MODEL.dim)),
            num_particles=200,
            seed=7,
            jitter_var=jitter,
            backend=backend,
            on_deprivation="reinvigorate",
        )
        for s, a, s2 in hist:
            b = b.update(s, a, s2)
        out.append(b.mean())
    assert np.max(np.abs(out[0] - out[1])) > 1e-12


def test_unknown_backend_is_refused():
    with pytest.raises(ValueError, match="backend"):
        WeightedParticles(None, np.zeros((3, 1)), backend="gpu")
