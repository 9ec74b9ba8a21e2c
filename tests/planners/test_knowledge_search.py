"""POMCP's knowledge levels in both engines (hybridsa/models/knowledge.py; kernel.py's ``know``): the prior counts and
values at expansion, illegal slots never chosen, rollouts over the preferred actions only, the real history's
counters through reset and advance, the engines' agreement in distribution, and the published configs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hybridsa.beliefs.categorical import CategoricalBelief
from hybridsa.domains.knowledge import published_knowledge
from hybridsa.domains.rocksample import BAD, NONE, SAMPLE, SOUTH, RockSample, make_rocksample_problem
from hybridsa.domains.rocksample_knowledge import RockSampleKnowledge
from hybridsa.domains.tag import make_tag_problem
from hybridsa.models.knowledge import discount_horizon
from hybridsa.planners.search.compiled import CompiledMCTS
from hybridsa.planners.search.mcts import MCTS, MCTSSettings
from tests.planners.test_compiled_equivalence import ALPHA, Z_MAX, compare

ENGINES = [MCTS, CompiledMCTS]
CONF = Path(__file__).resolve().parents[2] / "conf"
GAMMA = 0.95


@pytest.fixture(scope="module")
def rs78():
    return make_rocksample_problem(7, 8)


def slots(planner, node: int) -> tuple[list, list, int]:
    """``(n, q, state)`` of a node's slots in either engine."""
    if isinstance(planner, CompiledMCTS):
        t = planner.tree
        k = int(planner.lowered.legal_count[t.node_state[node]])
        return t.edge_n[node, :k].tolist(), t.edge_q[node, :k].tolist(), int(t.node_state[node])
    t = planner.tree
    return list(t.child_n[node]), list(t.child_q[node]), t.state[node]


@pytest.mark.parametrize("engine", ENGINES)
def test_prior_counts_and_values_at_expansion(engine, rs78):
    """After one simulation the root (primed at plan) and the one expanded node carry the knowledge's prior: preferred
    slots n = 10, q = the top value (10); legal ones n = 0 (the root's chosen slot has one visit more)."""
    p = rs78
    know = published_knowledge(p.model)
    pl = engine(p.model, MCTSSettings(max_depth=90, exploration=20.0, seed=3), knowledge=know)
    pl.plan(p.initial_state, p.prior, 1)
    assert pl.num_nodes == 2
    for node in (0, 1):
        n, q, s = slots(pl, node)
        counters = know.initial()  # a move or a first check: no counter the rule reads at node 1 changes...
        lv = know.levels(s, counters)
        for j, a in enumerate(p.model.actions(s)):
            if node == 0 and n[j] == 11:
                continue  # the slot the simulation took
            assert (n[j], q[j]) == ((10, 10.0) if lv[a] == 2 else (0, 0.0)), (node, a)
    # ... as the first simulation takes north (every root slot ties at n = 10, q = 10: the first wins)
    assert slots(pl, 1)[2] == p.initial_state + 7


@pytest.mark.parametrize("engine", ENGINES)
def test_illegal_slots_are_never_chosen(engine, rs78):
    """Standing on rock 1 after sampling it: sampling it again and checking it are illegal (POMCP's GenerateLegal),
    so their root slots stay unvisited under any budget; the model itself allows both."""
    p = rs78
    m = p.model
    on1 = 1 * 7 + 0  # rock 1 at (0, 1)
    pl = engine(m, MCTSSettings(max_depth=30, exploration=20.0, seed=0), knowledge=published_knowledge(m))
    pl.reset()
    pl.advance(SOUTH, (p.initial_state - 7) * 3 + NONE)
    pl.advance(SOUTH, on1 * 3 + NONE)
    pl.advance(SAMPLE, on1 * 3 + NONE)
    belief = CategoricalBelief.uniform(m.num_hidden, m).update(on1, SAMPLE, on1, on1 * 3 + NONE)
    res = pl.plan(on1, belief, 3000)
    assert SAMPLE in m.actions(on1) and 5 + 1 in m.actions(on1)
    assert res.visits[SAMPLE] == 0 and res.visits[5 + 1] == 0
    assert np.isnan(res.q_values[SAMPLE]) and res.action not in (SAMPLE, 5 + 1)
    n, q, _ = slots(pl, 0)
    acts = list(m.actions(on1))
    assert q[acts.index(SAMPLE)] == -np.inf and n[acts.index(SAMPLE)] == 0


def all_bad_planner(engine, p, rollout: str):
    """A planner whose real history read every rock bad twice (net -2): every rock looks bad after any one more
    reading, so the preferred set of every rollout state is {east} (tree level legal: no prior counts), and one
    node (max_nodes=1) sends every simulation into a rollout after the root's action."""
    m = p.model
    know = RockSampleKnowledge(m, tree="legal", rollout=rollout)
    st = MCTSSettings(max_depth=90, exploration=20.0, max_nodes=1, seed=5)
    pl = engine(m, st, knowledge=know)
    for i in range(m.k):
        for _ in range(2):
            pl.advance(5 + i, p.initial_state * 3 + BAD)
    return pl


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("rollout", ["preferred", "legal"])
def test_rollouts_choose_preferred_actions_only(engine, rollout, rs78):
    """With preferred rollouts each root action's return is deterministic: straight east to the exit, so east is worth
    10 γ^6 from (0, 3) and every other root action 10 γ^7.  Legal rollouts (the control) do not reproduce it."""
    p = rs78
    pl = all_bad_planner(engine, p, rollout)
    res = pl.plan(p.initial_state, p.prior, 400)
    want = {a: 10 * GAMMA ** (6 if a == 1 else 7) for a in p.model.actions(p.initial_state)}
    got = {a: res.q_values[a] for a in want}
    exact = all(abs(got[a] - want[a]) < 1e-9 for a in want)
    assert exact == (rollout == "preferred"), (got, want)


@pytest.mark.parametrize("engine", ENGINES)
def test_counters_follow_reset_and_advance(engine, rs78):
    p = rs78
    know = published_knowledge(p.model)
    pl = engine(p.model, MCTSSettings(max_depth=10, seed=0, reuse_tree=False), knowledge=know)
    s = p.initial_state
    pl.plan(s, p.prior, 20)
    pl.advance(5 + 2, s * 3 + BAD)  # reuse_tree=False: the tree goes, the counters take the step
    assert pl._counters == know.counters_after([(5 + 2, s * 3 + BAD)])
    pl.plan(s, p.prior, 20)  # a plan that cannot keep the tree does not reset the counters
    assert pl._counters[2] == -1
    pl.reset()
    assert pl._counters == know.initial()


def test_knowledge_refusals(rs78):
    m = rs78.model
    for engine in ENGINES:
        with pytest.raises(ValueError, match="ucb1"):
            engine(m, MCTSSettings(selection="puct"), knowledge=published_knowledge(m))
        with pytest.raises(TypeError, match="ActionKnowledge"):
            engine(m, MCTSSettings(), knowledge=object())


# --- the engines agree in distribution (tests/planners/test_compiled_equivalence.py's statistics)
SMALL = RockSample(5, [(1, 1), (3, 2), (4, 4)])
SMALL_S0 = 2 * 5
TAG = make_tag_problem(robot_start=12)


class NoChecks(RockSampleKnowledge):
    """A perturbed rule: checks are never preferred (the control the equivalence test must refuse)."""

    def preferred(self, s, c):
        return tuple(a for a in super().preferred(s, c) if a < 5)


def searches(engine, know, n, seed0, sims=300, tag=False):
    """``n`` seeded searches: SMALL from its start, or Tag after one real step east (so the rule has a history)."""
    if tag:
        model, s0, belief = TAG.model, TAG.initial_state + 1, TAG.prior.update(12, 1, 13, 2 * 13)
    else:
        model, s0, belief = SMALL, SMALL_S0, CategoricalBelief.uniform(SMALL.num_hidden, SMALL)
    Q, V, acts = [], [], []
    for i in range(n):
        pl = engine(model, MCTSSettings(max_depth=30, exploration=20.0, seed=seed0 + i), knowledge=know)
        if tag:
            pl.advance(1, 2 * 13)
        res = pl.plan(s0, belief, sims)
        Q.append(res.q_values)
        V.append(res.visits / res.visits.sum())
        acts.append(res.action)
    return np.array(Q), np.array(V), np.array(acts)


@pytest.fixture(scope="module")
def compiled_small():
    return searches(CompiledMCTS, RockSampleKnowledge(SMALL), 300, 100_000)


def test_engines_agree_in_distribution(compiled_small):
    py = searches(MCTS, RockSampleKnowledge(SMALL), 100, 0)
    stats = compare(py, compiled_small, SMALL.num_actions)
    assert stats["z_q"] < Z_MAX and stats["z_visits"] < Z_MAX and stats["p_action"] > ALPHA, stats


def test_engines_agree_on_tag():
    know = published_knowledge(TAG.model)
    py = searches(MCTS, know, 100, 0, sims=200, tag=True)
    co = searches(CompiledMCTS, know, 300, 100_000, sims=200, tag=True)
    stats = compare(py, co, TAG.model.num_actions)
    assert stats["z_q"] < Z_MAX and stats["z_visits"] < Z_MAX and stats["p_action"] > ALPHA, stats


def test_a_perturbed_rule_fails_the_equivalence(compiled_small):
    py = searches(MCTS, NoChecks(SMALL), 100, 0)
    stats = compare(py, compiled_small, SMALL.num_actions)
    assert not (stats["z_q"] < Z_MAX and stats["z_visits"] < Z_MAX and stats["p_action"] > ALPHA), stats


# --- the published configs
def test_published_planner_config_builds_both_domains():
    from omegaconf import OmegaConf

    from hybridsa.runs.build_planner import build_planner

    cfg = OmegaConf.load(CONF / "planner" / "pomcp_published.yaml")
    cfg.factory.backend = "auto"
    assert cfg.settings.max_depth == discount_horizon(GAMMA) == 90 and cfg.budget == 1.0
    for problem, c in ((make_rocksample_problem(7, 8), 20.0), (make_tag_problem(), 10.0)):
        pl = build_planner(cfg, problem, seed=0)
        assert pl.settings.exploration == c and pl.settings.max_depth == 90
        assert pl.knowledge.prior_count == 10 and pl.knowledge.prior_value == 10.0
        assert pl.plan(problem.initial_state, problem.prior, 50).info["engine"] == "compiled"


def test_published_experiment_composes_and_validates():
    from hydra import compose, initialize_config_dir

    from hybridsa.experiments.config import register_configs
    from hybridsa.runs.validate import validate_config

    register_configs()
    with initialize_config_dir(version_base="1.3", config_dir=str(CONF)):
        cfg = compose("eval", overrides=["experiment=standard_published"])
    validate_config(cfg)
    assert cfg.planner.name == "pomcp_published" and cfg.planner.budget == 1.0
    assert set(cfg.baselines) == {"pomcp_standard", "random"}
    assert cfg.baselines.pomcp_standard.budget == 1.0 and cfg.baselines.pomcp_standard.settings.max_depth == 30
