"""Self-play episodes that produce search targets, in worker processes.

One job = some episodes of one problem with one network (or none: pure MCTS at iteration 0).
Everything a job needs travels as plain data (the domain's factory config, the engine settings,
the network weights), so a job is a pure function of its arguments and its seeds: the rows do not
depend on how many workers ran them, nor where.  Jobs run in a spawn-context process pool with one
torch thread per process, or through submitit, locally or as SLURM array tasks (``trainer.executor``,
hybridsa/learn/executors.py); whole training runs also fan out through Hydra's launchers.
"""

from __future__ import annotations

from hybridsa.learn.data import legal_mask
from hybridsa.learn.executors import run_all
from hybridsa.runs.build_planner import build_planner
from hybridsa.runs.episodes import run_episode
from hybridsa.types import Budget


def build_problem(domain_factory: dict):
    from hydra.utils import instantiate

    return instantiate(domain_factory)


def search_config(
    settings: dict,
    payload: dict | None,
    rollout_steps: int = 0,
    prior_mix: float = 0.0,
    backend: str = "auto",
    belief_at: str = "node",
) -> dict:
    """The planner config of a self-play search: pure MCTS (UCB1, random rollouts) without a net,
    else guided search (built by :func:`hybridsa.runs.build_planner.build_planner`, like every planner)."""
    if payload is None:
        return {
            "name": "selfplay_pure",
            "settings": {**settings, "selection": "ucb1"},
            "factory": {"_target_": "hybridsa.planners.make.mcts", "backend": backend},
        }
    return {
        "name": "selfplay_guided",
        "settings": settings,
        "factory": {
            "_target_": "hybridsa.learn.guided.guided_mcts",
            "rollout_steps": rollout_steps,
            "prior_mix": prior_mix,
            "backend": backend,
            "belief_at": belief_at,
        },
    }


def build_search(
    problem,
    settings: dict,
    payload: dict | None,
    rollout_steps: int = 0,
    prior_mix: float = 0.0,
    backend: str = "auto",
    belief_at: str = "node",
):
    """The self-play planner of ``settings`` (MCTSSettings fields, with ``seed``) and net ``payload``."""
    from hybridsa.learn.features import FeatureEncoder, FeatureSpec
    from hybridsa.learn.guide import Guide, net_from_payload
    from hybridsa.learn.nets import NumpyNet

    pcfg = search_config(settings, payload, rollout_steps, prior_mix, backend, belief_at)
    if payload is None:
        return build_planner(pcfg, problem, settings["seed"])
    meta = payload["meta"]
    enc = FeatureEncoder(problem.model, problem.prior, FeatureSpec(**meta["features"]), problem.initial_state)
    guide = Guide(NumpyNet(net_from_payload(payload)), enc, meta=meta)
    return build_planner(pcfg, problem, settings["seed"], guide=guide)


def play_episodes(job: dict) -> dict:
    """Run the episodes of one job.

    Args:
        job: ``domain_factory`` (dict config), ``settings`` (MCTSSettings fields), ``payload``
            (``{"meta", "net"}`` or None), ``feature_spec`` (dict), ``seeds`` [(world seed, planner
            seed)], ``budget`` (simulations), optional ``rollout_steps``, ``prior_mix``.

    Returns:
        ``{"rows": [per decision: features, root_value, return_to_go, visits, mask, key], "returns":
        [per episode], "simulations": int, "seconds": float}``; ``key`` is ``(togo, s, belief.key())``
        when the belief has a key (for exact relabelling), else None.
    """
    from hybridsa.learn.features import FeatureEncoder, FeatureSpec

    problem = build_problem(job["domain_factory"])
    enc = FeatureEncoder(problem.model, problem.prior, FeatureSpec(**job["feature_spec"]), problem.initial_state)
    rows, returns, sims, secs = [], [], 0, 0.0
    budget = Budget.of(job["budget"])
    for world_seed, planner_seed in job["seeds"]:
        planner = build_search(
            problem,
            {**job["settings"], "seed": planner_seed},
            job["payload"],
            job.get("rollout_steps", 0),
            job.get("prior_mix", 0.0),
            job.get("backend", "auto"),
            job.get("belief_at", "node"),
        )
        ep, rewards = [], []

        def record(s, belief, left, res, r, ep=ep, rewards=rewards, planner=planner):
            togo = left if left is not None else planner.settings.max_depth
            key = (togo, s, belief.key()) if hasattr(belief, "key") else None
            ep.append(
                {
                    "features": enc(s, belief, togo),
                    "root_value": res.value,
                    "visits": res.visits,
                    "mask": legal_mask(problem.model, s),
                    "key": key,
                }
            )
            rewards.append(r)

        out = run_episode(problem, planner, budget, world_seed, on_decision=record)
        secs += out.mean_decision_seconds * out.steps
        sims += round(out.simulations * out.steps)
        gamma = problem.env.discount
        g = 0.0
        for k in range(len(ep) - 1, -1, -1):
            g = rewards[k] + gamma * g
            ep[k]["return_to_go"] = g
        returns.append(ep[0]["return_to_go"] if ep else 0.0)
        rows.extend(ep)
    return {"rows": rows, "returns": returns, "simulations": sims, "seconds": secs}


def run_jobs(
    jobs: list[dict], workers: int, executor: str = "processes", submitit: dict | None = None, runner=None
) -> list[dict]:
    """Run self-play jobs in ``workers`` spawn processes (0: in this process), or through submitit
    (hybridsa/learn/executors.py); results in job order.  ``runner``: a :class:`~hybridsa.learn.executors.JobRunner`
    to run them in (its pool kept alive between batches; then ``workers``, ``executor`` and ``submitit`` are its)."""
    if runner is not None:
        return runner.map(play_episodes, jobs)
    return run_all(play_episodes, jobs, workers, executor, submitit)


def split_seeds(seeds: list, parts: int) -> list[list]:
    """Split into at most ``parts`` contiguous non-empty chunks (order kept)."""
    parts = max(1, min(parts, len(seeds)))
    k, r = divmod(len(seeds), parts)
    out, i = [], 0
    for p in range(parts):
        n = k + (p < r)
        out.append(seeds[i : i + n])
        i += n
    return [c for c in out if c]
