"""StateParticles (hybridsa/beliefs/state_particles.py): a particle belief over a categorical hidden index.

RockSample(7, 8) as conf/domain/rocksample_7_8.yaml builds it, whose exact belief (256 rock masks) is the reference;
Tag for the generic path (``likelihood`` rows, no domain proposal).
"""

from pathlib import Path

import numpy as np
import pytest
from hydra.utils import instantiate
from omegaconf import OmegaConf

import hybridsa
from hybridsa.beliefs.mixture_table import CATEGORICAL
from hybridsa.beliefs.state_particles import StateParticles, propagate_rows, state_particle_belief
from hybridsa.domains.rocksample import BAD, EAST, GOOD, NONE, SAMPLE, SOUTH
from hybridsa.domains.tag import make_tag_problem
from hybridsa.types import make_rngs
from tests.contracts import check_belief, check_planner

CONF = Path(__file__).resolve().parents[2] / "conf"

#: RockSample(7, 8) from its start (0, 3): every rock checked from afar, two steps east, a check of rock 4 at (2, 4),
#: north onto it, sample it, then more checks (19 real steps, 14 of them checks).
ACTIONS = [5, 6, 7, 8, 9, 10, 11, 12, EAST, EAST, 9, 0, SAMPLE, 10, 9, 12, 5, 11, 8]
N = 20_000
#: The filter's standard error of a rock marginal, as a multiple of an independent sample's sqrt(p(1-p)/N): resampling
#: a static rock mask correlates the particles.  Measured over 20 seeds of this walk (the z-scores of the 7
#: uncollected rocks against the exact posterior): standard deviation 1.48.
INFLATION = 1.5


@pytest.fixture(scope="module")
def problem():
    spec = OmegaConf.load(CONF / "domain" / "rocksample_7_8.yaml")
    return instantiate(spec.factory)


def walk(problem, world: int, actions=ACTIONS):
    """The real steps ``(s, a, s2, o)`` of ``actions`` from the start, in a world drawn from seed ``world``."""
    np_rng, rng = make_rngs(world)
    s, x = problem.initial_state, problem.sample_hidden(np_rng)
    steps = []
    for a in actions:
        assert a in problem.model.actions(s), (a, s)
        s2, x, _r, _done, o = problem.model.step(s, x, a, rng)
        steps.append((s, a, s2, o))
        s = s2
    return steps


def condition(belief, steps):
    for step in steps:
        belief = belief.update(*step)
    return belief


def rock_marginals(xs, k: int = 8) -> np.ndarray:
    """P(rock i good) of hidden masks ``xs`` (n,) (the fraction with bit i set), shape (k,)."""
    return ((np.asarray(xs)[:, None] >> np.arange(k)) & 1).mean(0)


def exact_marginals(problem, steps) -> np.ndarray:
    p = condition(problem.prior, steps).probs
    return p @ ((np.arange(len(p))[:, None] >> np.arange(8)) & 1)


def z_scores(problem, belief, steps) -> np.ndarray:
    """(particle - exact) / the filter's standard error per rock (0 where the exact marginal is 0 or 1 and matched)."""
    pe = exact_marginals(problem, steps)
    diff = rock_marginals(condition(belief, steps).particles) - pe
    se = INFLATION * np.sqrt(pe * (1 - pe) / N)
    return np.where(se > 0, diff / np.where(se > 0, se, 1.0), np.where(diff == 0, 0.0, np.inf))


def particles(problem, seed: int, n: int = N, **kw) -> StateParticles:
    return state_particle_belief(problem, seed=seed, num_particles=n, **kw)


class FlippedSensor:
    """RockSample with the meaning of its readings swapped (good <-> bad) wherever the belief reads them: the
    perturbed update the agreement check must catch."""

    def __init__(self, model):
        self.m, self.num_hidden = model, model.num_hidden

    @staticmethod
    def flip(a, o):
        return o if a < 5 or o is None or o % 3 == NONE else o - o % 3 + (GOOD if o % 3 == BAD else BAD)

    def hist(self, history):
        return tuple((s, a, s2, self.flip(a, o)) for s, a, s2, o in history)

    def propagate_hidden(self, s, a, s2, o, xs, u):
        return self.m.propagate_hidden(s, a, s2, self.flip(a, o), xs, u)

    def propose_hidden(self, history, xs, k, rng, invariant):
        return self.m.propose_hidden(self.hist(history), xs, k, rng, invariant)

    def move_hidden(self, history, xs, rng):
        return self.m.move_hidden(self.hist(history), xs, rng)


@pytest.mark.parametrize("world", [0, 1, 2])
def test_rock_marginals_agree_with_the_exact_belief(problem, world):
    """After 19 real steps (14 checks and a sample), each rock's P(good) is within 4 of the filter's standard errors
    of the exact posterior's, with n/16 reinvigorated particles a step; the sampled rock is bad in every particle."""
    steps = walk(problem, world)
    z = z_scores(problem, particles(problem, seed=world), steps)
    assert np.all(np.abs(z) < 4.0), np.round(z, 2)
    assert rock_marginals(condition(particles(problem, seed=world, n=100), steps).particles)[4] == 0.0


@pytest.mark.parametrize("world", [0, 1, 2])
def test_a_flipped_likelihood_fails_the_same_check(problem, world):
    steps = walk(problem, world)
    b = StateParticles(
        FlippedSensor(problem.model), num_particles=N, prior_sampler=lambda r, k: problem.prior.sample(r, k), seed=world
    )
    assert np.abs(z_scores(problem, b, steps)).max() > 4.0


def test_without_the_move_the_filter_fails_the_check(problem):
    """POMCP's filter alone (no MCMC move): the rock mask is static, so resampling only ever loses distinct masks and
    the marginals drift well beyond sampling error (why RockSample's ``move_hidden`` runs after each update)."""
    worst = [
        np.abs(z_scores(problem, particles(problem, seed=w, move=False), walk(problem, w))).max() for w in range(3)
    ]
    assert max(worst) > 4.0, worst


def test_n_over_16_reinvigorated_each_step(problem):
    steps = walk(problem, 0)
    b = condition(particles(problem, seed=0, n=4096), steps)
    assert b.deprivations == 0 and b.reinvigorations == len(steps) * (4096 // 16)
    assert b.num_particles == 4096 and b.history == tuple(steps)


def test_contract(problem):
    b = particles(problem, seed=0, n=2000)
    s = problem.initial_state
    check_belief(b, (s, 5, s, s * 3 + GOOD))


def test_same_seed_same_particles(problem):
    steps = walk(problem, 1)
    a, b = condition(particles(problem, 7, n=2000), steps), condition(particles(problem, 7, n=2000), steps)
    np.testing.assert_array_equal(a.particles, b.particles)
    assert a.reinvigorations == b.reinvigorations and a.log_evidence == b.log_evidence
    c = condition(particles(problem, np.random.SeedSequence(8), n=2000), steps)
    assert not np.array_equal(a.particles, c.particles)
    # updating one belief twice with the same step gives the same child (its stream is fixed by the update count)
    first = particles(problem, 7, n=2000)
    np.testing.assert_array_equal(first.update(*steps[0]).particles, first.update(*steps[0]).particles)


def to_rock1_and_check(problem):
    """South twice to rock 1's cell (0, 1), then check it there: an exact reading (the sensor is perfect at distance
    0).  Returns the belief after those steps and the state."""
    m = problem.model
    steps = walk(problem, 3, [SOUTH, SOUTH, 6])
    s = steps[-1][2]
    assert m.rock_at[s] == 1 and m.accuracy[s][1] == 1.0
    return condition(particles(problem, seed=3, n=4000), steps), steps


def test_deprivation_refills_from_the_proposal(problem):
    """The opposite of an exact reading, again from the same cell: no particle explains it.  The belief counts a
    deprivation, refills all n from the proposal (rock 1 flipped) and stays usable."""
    b, steps = to_rock1_and_check(problem)
    s, _a, _s2, o = steps[-1]
    seen = o % 3
    assert np.all(((b.particles >> 1) & 1) == (seen == GOOD))
    wrong = s * 3 + (BAD if seen == GOOD else GOOD)
    after = b.update(s, 6, s, wrong)
    assert after.deprivations == 1 and b.deprivations == 0
    assert after.reinvigorations - b.reinvigorations == after.num_particles == b.num_particles
    assert np.all(((after.particles >> 1) & 1) == (seen != GOOD))  # consistent with the latest reading
    # usable: samples, a root table, more updates
    assert len(after.sample(np.random.default_rng(0), 10)) == 10
    assert after.lower_root().comp.shape[0] >= 1
    nxt = after.update(s, EAST, s + 1, (s + 1) * 3 + NONE)
    assert nxt.deprivations == 1 and nxt.num_particles == b.num_particles


def test_an_observation_no_state_explains_is_skipped(problem):
    """A move that lands elsewhere than the grid says: even the proposal finds nothing, so the belief keeps its
    particles and its history (the observation is skipped) and counts the deprivation."""
    b, _steps = to_rock1_and_check(problem)
    s = b.history[-1][2]
    after = b.update(s, EAST, s, s * 3 + NONE)  # east from (0, 1) reaches (1, 1), not s
    assert after.deprivations == 1 and after.reinvigorations == b.reinvigorations
    np.testing.assert_array_equal(after.particles, b.particles)
    assert after.history == b.history
    check_belief(after, (s, EAST, s + 1, (s + 1) * 3 + NONE))


def test_generic_rows_agree_with_rocksample_vectorised_step(problem):
    """The compiled gather of ``likelihood`` rows (every model with a likelihood) gives RockSample's own step."""
    m = problem.model
    rng = np.random.default_rng(0)
    xs = rng.integers(m.num_hidden, size=500)
    for s, a, s2, o in walk(problem, 0)[:13]:
        L = m.likelihood(s, a, s2, o).tocsr()
        x2, w = np.empty(500, dtype=np.int64), np.empty(500)
        propagate_rows(L.indptr, L.indices, L.data, xs, rng.random(500), x2, w)
        y2, v = m.propagate_hidden(s, a, s2, o, xs, None)
        np.testing.assert_allclose(w, v, atol=1e-12)
        np.testing.assert_array_equal(x2[w > 0], y2[w > 0])
        xs = y2


def test_lower_root_table_and_compiled_planning(problem):
    b = condition(particles(problem, seed=0, n=4096), walk(problem, 0)[:10])
    table = b.lower_root()
    support, counts = np.unique(b.particles, return_counts=True)
    assert table.kind == CATEGORICAL
    np.testing.assert_array_equal(table.comp[:, 0], support)  # sorted distinct: the search checks the last
    np.testing.assert_allclose(np.diff(np.concatenate([[0.0], table.cum])), counts)
    s = b.history[-1][2]
    for backend in ("compiled", "python"):
        planner = hybridsa.make_planner(problem, backend=backend, seed=0, max_depth=15, exploration=10.0)
        res = check_planner(planner, s, b, problem.model, simulations=300)
        assert res.info["engine"] == backend


def test_tag_generic_path_tracks_the_exact_belief():
    """Tag has no domain proposal: its opponent moves, so the filter keeps its own diversity; the generic proposal
    (current particles, moved again) stays within a few per cent of the exact belief, and after "seen" every particle
    is the robot's cell."""
    p = make_tag_problem()
    m = p.model
    for world in range(2):
        b, exact = state_particle_belief(p, seed=world, num_particles=4096), p.prior
        np_rng, rng = make_rngs(world)
        s, x = p.initial_state, p.sample_hidden(np_rng)
        for _ in range(30):
            a = int(np_rng.integers(4))
            s2, x, _r, _done, o = m.step(s, x, a, rng)
            b, exact = b.update(s, a, s2, o), exact.update(s, a, s2, o)
            if o % 2:
                assert np.all(b.particles == s2)
            s = s2
        assert 0.5 * np.abs(b.probs - exact.probs).sum() < 0.05
        assert b.deprivations == 0


def test_configs_select_the_particle_belief(problem):
    """``belief=particles`` gives the main planner StateParticles with the configured n (POMCP: the simulation
    count), and the episode row names the belief and carries the counters."""
    from hydra import compose, initialize_config_dir

    from hybridsa.experiments.config import register_configs
    from hybridsa.experiments.run import episode_row
    from hybridsa.runs.build_planner import planner_belief

    register_configs()
    over = ["experiment=standard", "domain=rocksample_7_8", "belief=particles", "planner.belief.num_particles=512"]
    with initialize_config_dir(version_base="1.3", config_dir=str(CONF)):
        root = compose("eval", overrides=over)
        plain = compose("eval", overrides=over[:2])
    assert plain.planner.belief is None
    b = planner_belief(root.planner, problem, seed=5)
    assert isinstance(b, StateParticles) and b.num_particles == 512 and b.model is problem.model
    row = episode_row("standard", root, root.planner, 20, {"budget": 20}, seed=0, max_steps=4)
    assert row["belief"] == "StateParticles" and row["deprivations"] == 0
    # one update per step, but none after a step that ends the episode
    assert row["reinvigorations"] in (row["steps"] * 512 // 16, (row["steps"] - 1) * 512 // 16)
