"""One episode of a planner in a Problem: plan, act in the true world, update the real belief."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from hybridsa.types import Budget, ImpossibleObservation, Problem, make_rngs


@dataclass
class EpisodeResult:
    """Attributes:
    ret: the discounted return (a cost is negative).
    steps: real steps taken.
    failed: the episode hit ``max_steps`` in a problem where that is a failure.
    mean_decision_seconds: mean wall time per decision.
    simulations: mean simulations per decision.
    belief_lost: the real belief met an observation it ruled out (approximate beliefs only).
    engine: the search back end that ran ("python", "compiled"; "none" for planners that do not
        search), from the planners' ``PlanResult.info["engine"]``.
    reinvigorations: times the real belief redrew its particles after deprivation (the θ particle beliefs); for
        StateParticles, the fresh particles it drew from its proposal in all (n/16 a step, n on a refill).
    deprivations: real observations no particle could explain (skipped or reinvigorated).
    update_seconds: mean wall time of the real belief update per decision.
    sampling_seconds: mean wall time of the root sampling inside the search per decision (when
        the planner reports it: ``PlanResult.info["sampling_seconds"]``).
    """

    ret: float
    steps: int
    failed: bool
    mean_decision_seconds: float
    simulations: float
    belief_lost: bool = False
    engine: str = "none"
    reinvigorations: int = 0
    deprivations: int = 0
    update_seconds: float = 0.0
    sampling_seconds: float = 0.0


def run_episode(
    problem: Problem,
    planner,
    budget: Budget | float | None,
    seed: int,
    on_decision: Callable | None = None,
    charge_belief_update: bool = False,
) -> EpisodeResult:
    """Run one episode; the world's randomness depends only on ``seed`` (common random numbers).

    Args:
        on_decision: optional ``f(s, belief, steps_left, plan_result, reward)`` called after each
            real step with the state and belief the decision was made in (self-play records its
            training targets through it); ``steps_left`` is None unless the problem has a finite
            horizon.
        charge_belief_update: equal *total* time: with a seconds budget, the time the real belief
            update took after the previous decision is taken out of the next decision's budget
            (the seed's setting: "the belief must be updated for every sample"; root sampling is
            inside the search already). A decision keeps at least 1 % of its budget.

    A run that ends in one of ``problem.info["failure_states"]`` (a shoal, a crash) failed, as does
    one that hits ``max_steps`` where that is a failure.

    The true hidden start and the world's transitions are drawn from streams derived from
    ``seed`` alone, so every planner meets the same worlds for the same seed.

    Raises:
        ImpossibleObservation: if an exact belief rules out what the true world produced (a
            model/world mismatch worth knowing about), unless the belief reinvigorates.
    """
    world_np, world_rng = make_rngs(np.random.default_rng([seed, 0]))
    s, x = problem.initial_state, problem.sample_hidden(world_np)
    belief = problem.prior
    env, gamma = problem.env, problem.env.discount
    planner.reset()
    if hasattr(planner, "observe_truth"):  # the clairvoyant baseline is told the true hidden part
        planner.observe_truth(x)
    ret, disc, steps, done, secs, sims, lost, engine = 0.0, 1.0, 0, False, 0.0, 0, False, "none"
    update_secs = sampling_secs = last_update = 0.0
    base = None if budget is None else Budget.of(budget)
    while steps < problem.max_steps and not done:
        t0 = time.perf_counter()
        left = problem.max_steps - steps if problem.finite_horizon else None
        this = base
        if charge_belief_update and base is not None and base.seconds is not None:
            this = Budget(base.simulations, max(base.seconds - last_update, 0.01 * base.seconds))
        res = planner.plan(s, belief, this, steps_left=left)
        secs += time.perf_counter() - t0
        sims += res.simulations
        engine = res.info.get("engine", engine)
        sampling_secs += res.info.get("sampling_seconds", 0.0)
        s2, x, r, done, o = env.step(s, x, res.action, world_rng)
        if hasattr(planner, "observe_truth"):
            planner.observe_truth(x)
        if on_decision is not None:
            on_decision(s, belief, left, res, r)
        ret += disc * r
        disc *= gamma
        steps += 1
        last_update = 0.0
        if not done:
            tu = time.perf_counter()
            try:
                belief = belief.update(s, res.action, s2, o)
            except ImpossibleObservation:
                if problem.env is problem.model:
                    raise
                lost = True  # the planner's model is wrong about the world: keep the old belief
            last_update = time.perf_counter() - tu
            update_secs += last_update
        planner.advance(res.action, o)
        s = s2
    failed = ((not done) and problem.timeout_is_failure) or (done and s in problem.info.get("failure_states", ()))
    n = max(steps, 1)
    return EpisodeResult(
        ret,
        steps,
        failed,
        secs / n,
        sims / n,
        lost,
        engine,
        int(getattr(belief, "reinvigorations", 0)),
        int(getattr(belief, "deprivations", 0)),
        update_secs / n,
        sampling_secs / n,
    )
