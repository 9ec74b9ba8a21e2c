"""Planner factories: every planner config builds through ``make(problem, seed, settings, **kwargs)``.

``conf/planner/*.yaml`` names one of these (or another callable with the same signature, such as
:func:`hybridsa.planners.search.bidding.make_bidding_planner` or :func:`hybridsa.learn.guided.guided_mcts`)
under ``factory._target_``; :func:`hybridsa.runs.build_planner.build_planner` calls it. ``settings`` is
the config's typed :class:`~hybridsa.planners.search.mcts.MCTSSettings` with the planner's seed set.

A factory whose planner ignores budgets (a fixed policy, the exact solver) is marked with
:func:`budgetless`, so experiments do not sweep budgets over it.  A factory whose planner fits only some problems
(the exact solver, QMDP) may carry a size guard (:func:`guarded`): an experiment then skips the row, saying why,
where the guard refuses the problem (``conf/experiment/pomdp_file.yaml``: any file).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

from hybridsa.models.knowledge import ActionKnowledge
from hybridsa.planners.baselines.policies import PolicyPlanner
from hybridsa.planners.search.mcts import MCTS, MCTSSettings
from hybridsa.planners.solvers.exact import ExactPlanner, ExactSolver, ExactTooLarge, NotExplicit
from hybridsa.planners.solvers.qmdp import MAX_BYTES as QMDP_MAX_BYTES
from hybridsa.planners.solvers.qmdp import QMDPPlanner, mdp_arrays, q_bytes
from hybridsa.types import Problem


def budgetless(factory: Callable) -> Callable:
    """Mark a factory whose planners do not search (they take no budget)."""
    factory.uses_budget = False
    return factory


def guarded(check: Callable[..., str | None]) -> Callable[[Callable], Callable]:
    """Give a factory a size guard: ``check(problem, **factory_kwargs)`` returns why its planner cannot run on
    ``problem`` (a sentence), or None.  :func:`hybridsa.runs.build_planner.unfit_reason` calls it."""

    def mark(factory: Callable) -> Callable:
        factory.fits = check
        return factory

    return mark


BACKENDS = ("auto", "python", "compiled")


def mcts(
    problem: Problem,
    seed: int,
    settings: MCTSSettings,
    evaluator=None,
    prior=None,
    model: Callable[[Problem], object] | None = None,
    backend: str = "auto",
    knowledge=None,
    auto_exploration: bool = False,
):
    """The engine on the problem's model (POMCP, BAMCP, BAMCP-G/-PF: the belief is the config's).

    Args:
        evaluator: a leaf evaluator (default: random rollout).
        prior: a PUCT prior (default: uniform when ``settings.selection == "puct"``).
        model: ``problem -> planning model`` when the planner plans with a model other than the
            problem's (Ch.6's cont-MOMDP with its own n_m); default ``problem.model``.
        backend: see :func:`engine`.
        knowledge: a domain's legal and preferred actions (:class:`~hybridsa.models.knowledge.ActionKnowledge`),
            or a callable ``knowledge(model=planning model)`` that makes one (a config's ``_partial_``, e.g.
            :func:`hybridsa.domains.knowledge.published_knowledge`); None: none.
        auto_exploration: the exploration constant becomes the knowledge's ``reward_range`` (POMCP's
            ``AutoExploration``: 20 on RockSample, 10 on Tag); needs knowledge.

    Returns:
        an :class:`~hybridsa.planners.search.mcts.MCTS` or a
        :class:`~hybridsa.planners.search.compiled.CompiledMCTS` (the same public API).
    """
    m = problem.model if model is None else model(problem)
    if knowledge is not None and not isinstance(knowledge, ActionKnowledge):
        knowledge = knowledge(model=m)
    settings = replace(settings, seed=seed)
    if auto_exploration:
        if knowledge is None:
            raise ValueError("auto_exploration takes the knowledge's reward range: give knowledge")
        settings = replace(settings, exploration=float(knowledge.reward_range))
    return engine(m, settings, evaluator, prior, backend, knowledge)


def engine(model, settings: MCTSSettings, evaluator=None, prior=None, backend: str = "auto", knowledge=None):
    """The search engine on ``model``.

    Args:
        backend: "python" (the reference engine), "compiled" (the numba kernel; refuses a
            configuration that does not lower) or "auto" (compiled where the model, evaluator,
            prior and knowledge lower, else Python). ``PlanResult.info["engine"]`` says which ran.
        knowledge: None or an :class:`~hybridsa.models.knowledge.ActionKnowledge` (both engines take it).
    """
    if backend not in BACKENDS:
        raise ValueError(f"backend must be one of {BACKENDS}, got {backend!r}")
    if backend != "python":
        try:
            from hybridsa.planners.search.compiled import CompiledMCTS, can_compile  # numba: imported only here
        except ImportError as err:  # no numba: the Python engine runs everything
            if backend == "compiled":
                raise ValueError(f"backend 'compiled' needs numba ({err})") from err
            return MCTS(model, settings, evaluator=evaluator, prior=prior, knowledge=knowledge)
        if can_compile(model, evaluator, prior, knowledge):
            return CompiledMCTS(model, settings, evaluator=evaluator, prior=prior, knowledge=knowledge)
        if backend == "compiled":
            raise ValueError(
                f"backend 'compiled': {type(model).__name__} with evaluator "
                f"{type(evaluator).__name__} and prior {type(prior).__name__} does not lower; "
                "use backend=auto or python"
            )
    return MCTS(model, settings, evaluator=evaluator, prior=prior, knowledge=knowledge)


def make_planner(target, backend: str = "auto", seed: int = 0, evaluator=None, prior=None, knowledge=None, **settings):
    """The search engine for a problem, a ``.pomdp`` file or a model: the one-call API (``hybridsa.make_planner``).

    Args:
        target: a :class:`~hybridsa.types.Problem`, what :func:`hybridsa.io.read_pomdp` returns (both have a
            ``model``), or a model itself.
        backend: "auto" (the compiled kernel where the model, evaluator and prior lower, else the Python engine),
            "compiled" (refuses what does not lower, naming it) or "python".
        seed: the planner's seed (its randomness is this seed's alone).
        evaluator, prior: plug-ins (hybridsa/planners/search/plugins.py); default a random rollout and, under PUCT, uniform.
        knowledge: a domain's legal and preferred actions (hybridsa/models/knowledge.py), or None.
        settings: :class:`~hybridsa.planners.search.mcts.MCTSSettings` fields (``max_depth``, ``exploration``, ...).

    Returns:
        a planner with ``plan(s, belief, budget)``, ``advance`` and ``reset``; ``plan(...).info["engine"]`` says
        which engine ran.

    Raises:
        ValueError: an unknown backend or setting, or ``backend="compiled"`` on what does not lower.
    """
    fields = set(MCTSSettings.__dataclass_fields__) - {"seed"}
    unknown = set(settings) - fields
    if unknown:
        raise ValueError(f"unknown settings {sorted(unknown)}; the settings are {sorted(fields)}")
    model = getattr(target, "model", target)
    return engine(model, MCTSSettings(seed=seed, **settings), evaluator, prior, backend, knowledge)


@budgetless
def fixed_policy(problem: Problem, seed: int, settings: MCTSSettings, policy: Callable) -> PolicyPlanner:
    """A fixed policy: ``policy(model=problem.model)`` must return an object with ``act(s, belief, rng)``."""
    return PolicyPlanner(problem.model, policy(model=problem.model), seed=seed)


def _joint_states(model) -> int:
    return int(getattr(model, "num_states", 1)) * int(getattr(model, "num_hidden", 1))


def exact_fits(
    problem: Problem,
    max_entries: int = 2_000_000,
    max_states: int | None = None,
    max_horizon: int | None = None,
    **_,
) -> str | None:
    """Why :func:`exact` cannot run on ``problem``, or None; only with a guard asked for (``max_states`` or
    ``max_horizon`` set), so that an unguarded exact row still fails loudly, as before.

    Cheap tests first (joint states S * X <= ``max_states``, horizon ``max_steps <= max_horizon``), then the solve
    itself up to ``max_entries`` belief-tree entries: a small file can still have a belief tree that does not fit.
    """
    if max_states is None and max_horizon is None:
        return None
    n, h = _joint_states(problem.model), problem.max_steps
    if max_states is not None and n > max_states:
        return f"{n} states, over max_states={max_states}"
    if max_horizon is not None and h > max_horizon:
        return f"horizon {h}, over max_horizon={max_horizon}"
    try:
        ExactSolver(problem.model, problem.initial_state, problem.prior, h, max_entries)
    except (ExactTooLarge, NotExplicit) as err:
        return str(err)
    return None


@budgetless
@guarded(exact_fits)
def exact(
    problem: Problem,
    seed: int,
    settings: MCTSSettings,
    max_entries: int = 2_000_000,
    max_states: int | None = None,
    max_horizon: int | None = None,
) -> ExactPlanner:
    """The Bayes-optimal finite-horizon policy (horizon: the problem's ``max_steps``).

    ``max_states`` and ``max_horizon`` only feed the size guard (:func:`exact_fits`).
    """
    return ExactPlanner(problem.model, horizon=problem.max_steps, max_entries=max_entries)


def qmdp_horizon(problem: Problem) -> int | None:
    """QMDP's horizon on ``problem``: its ``max_steps`` when it has a finite horizon (or no discount), else None
    (the discounted infinite-horizon MDP: a continuing problem cut off at ``max_steps`` is not a finite-horizon one)."""
    if problem.finite_horizon or problem.model.discount >= 1.0:
        return problem.max_steps
    return None


def qmdp_fits(problem: Problem, max_bytes: int = QMDP_MAX_BYTES, **_) -> str | None:
    """Why :func:`qmdp` cannot run on ``problem`` (not a tabular POMDP; Q tables over ``max_bytes``), or None."""
    try:
        mdp_arrays(problem.model)
    except TypeError as err:
        return str(err)
    need = q_bytes(problem.model, qmdp_horizon(problem))
    if need > max_bytes:
        return f"its Q tables need {need / 2**20:.0f} MiB, over max_bytes={max_bytes / 2**20:.0f} MiB"
    return None


@budgetless
@guarded(qmdp_fits)
def qmdp(
    problem: Problem, seed: int, settings: MCTSSettings, max_bytes: int = QMDP_MAX_BYTES, epsilon: float = 1e-9
) -> QMDPPlanner:
    """QMDP on the problem's model (TabularPOMDP or SparsePOMDP; horizon: :func:`qmdp_horizon`)."""
    return QMDPPlanner(problem.model, qmdp_horizon(problem), epsilon=epsilon, max_bytes=max_bytes)
