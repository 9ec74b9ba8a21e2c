"""The experiment loop behind ``eval/evaluate.py``: settings x planners x episodes -> results files."""

from __future__ import annotations

import logging
import math
import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import replace
from pathlib import Path

from hydra.utils import instantiate
from omegaconf import DictConfig, OmegaConf
from tqdm import tqdm

from hybridsa.experiments.figures import plot_summary
from hybridsa.experiments.findings import YES, Point, point_verdict
from hybridsa.experiments.fingerprint import check_fingerprint, checkpoint_hashes
from hybridsa.experiments.grid import grid_points, planner_rows
from hybridsa.experiments.results import (
    EpisodesFile,
    add_regret,
    episode_key,
    setting_json,
    summarise,
    write_summary,
)
from hybridsa.experiments.run_lock import lock_run_dir
from hybridsa.planners.solvers.exact import ExactSolver
from hybridsa.runs.build_planner import build_planner, has_guard, planner_belief, unfit_reason
from hybridsa.runs.episodes import run_episode
from hybridsa.runs.seeds import eval_episode_seed, init_worker
from hybridsa.runs.validate import check_domain, check_planners, validate_config
from hybridsa.types import Budget, Problem

log = logging.getLogger(__name__)


def run(cfg: DictConfig, output_dir: str | os.PathLike) -> dict:
    """Run every (setting, planner, budget, episode) not already in ``episodes.csv``.

    The run directory is locked for the whole run (:func:`hybridsa.experiments.run_lock.lock_run_dir`):
    a second run into it is refused before it writes anything.

    Returns:
        the summary dict (also written to ``summary.json``); the figure goes beside it.

    Raises:
        ConfigError: a bad config value, a missing or malformed domain input (a ``.pomdp`` file), or a checkpoint
            a row loads is missing (nothing written yet).
        RunDirInUse: another run holds ``output_dir``.
        ValueError: ``output_dir`` holds episodes of a different config (or checkpoint content).
    """
    validate_config(cfg)
    check_domain(cfg)  # a missing or malformed input file: a config error, nothing written
    check_planners(cfg)  # a factory key the factory does not take (left from a replaced planner): likewise
    if cfg.experiment.reference not in (None, "exact"):
        raise ValueError(f"experiment.reference must be null or 'exact', got {cfg.experiment.reference!r}")
    checkpoints = checkpoint_hashes(cfg)  # before the lock: a missing net is a config error, nothing written
    out = Path(output_dir)
    with lock_run_dir(out):
        return _run_locked(cfg, out, checkpoints)


def _run_locked(cfg: DictConfig, out: Path, checkpoints: dict) -> dict:
    """:func:`run` with the run directory's lock held."""
    check_fingerprint(cfg, out, checkpoints)
    episodes = EpisodesFile(out / "episodes.csv")
    exp = cfg.experiment.name
    jobs, references, skipped = [], [], []
    for point, pcfg_root, named in grid_points(cfg):
        if cfg.experiment.reference == "exact":
            problem = instantiate(pcfg_root.domain.factory)
            solver = ExactSolver(problem.model, problem.initial_state, problem.prior, problem.max_steps)
            references.append(
                {
                    "domain": pcfg_root.domain.name,
                    "setting": named,
                    "value": solver.value,
                    "entries": solver.num_entries,
                }
            )
        rows, unfit = runnable_rows(pcfg_root)
        for key, pcfg, reason in unfit:
            log.warning("%s (%s) skipped on %s: %s", key, pcfg.name, pcfg_root.domain.name, reason)
            skipped.append(
                {"domain": pcfg_root.domain.name, "setting": named, "row": key, "planner": pcfg.name, "reason": reason}
            )
        for key, pcfg, budgets in rows:
            for budget in budgets:
                setting = dict(named, **({"budget": budget} if budget is not None else {}))
                for i in range(cfg.eval.episodes):
                    seed = eval_episode_seed(cfg.eval.seed, i, named if cfg.eval.seed_per_setting else None)
                    if episode_key(pcfg.name, setting, seed) not in episodes.done:
                        jobs.append((exp, pcfg_root, pcfg, budget, setting, seed))
    if cfg.eval.interleave:  # seed-major (stable: planner order kept within a seed); see EvalSettings
        jobs.sort(key=lambda job: job[5])
    workers = worker_count(cfg.eval.workers, len(jobs))
    bar = tqdm(total=len(jobs), desc=exp, disable=not cfg.eval.progress or bool(os.environ.get("CI")), unit="ep")
    rows = (episode_row(*job) for job in jobs) if workers <= 1 else _parallel_rows(jobs, workers)
    try:
        for row in rows:
            episodes.append(row)
            bar.update()
    finally:
        bar.close()
    summary = summarise(episodes.rows, exp)
    summary["plot"] = OmegaConf.to_container(cfg.experiment.plot)
    if references:
        add_regret(summary, references, episodes.rows)
    if skipped:
        summary["skipped"] = skipped
    write_summary(out / "summary.json", summary)
    plot_summary(summary, out / f"{exp}.png")
    return summary


def available_cpus() -> int:
    """The CPUs this process may run on (its affinity mask where the OS has one, e.g. under taskset or SLURM)."""
    if hasattr(os, "sched_getaffinity"):
        return max(1, len(os.sched_getaffinity(0)))
    return max(1, os.cpu_count() or 1)


def worker_count(requested: int, jobs: int, cpus: int | None = None) -> int:
    """The worker processes to start for ``jobs`` episodes: ``eval.workers``, at most the CPUs and the jobs.

    Why: each worker is a whole Python process with its own problem and planners (~250 MB), and more
    of them than CPUs only makes them share the CPUs (and skews seconds budgets); more than jobs would
    sit idle. A capped value is logged, so the user sees what ran.
    """
    cpus = available_cpus() if cpus is None else cpus
    n = max(1, min(requested, cpus, jobs))
    if n < requested:
        log.warning("eval.workers=%d capped at %d (%d CPUs available, %d episodes to run)", requested, n, cpus, jobs)
    return n


_PROBLEMS: dict[str, Problem] = {}  # per process: domain config (YAML) -> built Problem


def problem_of(root: DictConfig) -> Problem:
    """The Problem of ``root.domain``, built once per process and domain config."""
    key = OmegaConf.to_yaml(root.domain)
    problem = _PROBLEMS.get(key)
    if problem is None:
        problem = _PROBLEMS[key] = instantiate(root.domain.factory)
    return problem


def runnable_rows(root: DictConfig) -> tuple[list, list]:
    """The rows of :func:`~hybridsa.experiments.grid.planner_rows` at one point, split by their size guards.

    Returns:
        ``(rows, unfit)``: the ``(key, planner config, budgets)`` rows whose guard accepts the problem (or that have
        none), and ``(key, planner config, reason)`` for the others (hybridsa/planners/make.py, ``guarded``:
        the exact solver on a large file).  The problem is built only when some row has a guard.
    """
    rows = planner_rows(root)
    if not any(has_guard(pcfg) for _, pcfg, _ in rows):
        return rows, []
    problem = problem_of(root)
    keep, unfit = [], []
    for key, pcfg, budgets in rows:
        reason = unfit_reason(pcfg, problem)
        if reason is None:
            keep.append((key, pcfg, budgets))
        else:
            unfit.append((key, pcfg, reason))
    return keep, unfit


def episode_row(
    exp: str, root: DictConfig, pcfg: DictConfig, budget, setting: dict, seed: int, max_steps: int | None = None
) -> dict:
    """Run one episode and return its episodes.csv row (deterministic in ``seed`` alone).

    ``max_steps`` cuts the episode short (the smoke test, hybridsa/experiments/smoke.py): the planner is built for
    the problem as configured, and only the episode it acts in stops earlier.
    """
    problem = problem_of(root)
    planner = build_planner(pcfg, problem, seed=seed * 7919 + 1)
    if pcfg.belief is not None:
        problem = _with_prior(problem, planner_belief(pcfg, problem, seed=seed * 7919 + 2))
    if max_steps is not None:
        problem = _with_max_steps(problem, max_steps)
    res = run_episode(
        problem,
        planner,
        None if budget is None else Budget.of(budget),
        seed,
        charge_belief_update=root.eval.equal_total_time,
    )
    return {
        "experiment": exp,
        "domain": root.domain.name,
        "planner": pcfg.name,
        "belief": type(problem.prior).__name__,
        "setting": setting_json(setting),
        "seed": seed,
        "return": repr(res.ret),
        "steps": res.steps,
        "failed": res.failed,
        "mean_decision_seconds": repr(res.mean_decision_seconds),
        "simulations": repr(res.simulations),
        "engine": res.engine,
        "reinvigorations": res.reinvigorations,
        "deprivations": res.deprivations,
        "update_seconds": repr(res.update_seconds),
        "sampling_seconds": repr(res.sampling_seconds),
    }


def _parallel_rows(jobs: list, workers: int):
    """Yield rows as episodes finish in ``workers`` processes (spawned: safe with threads/torch).

    The workers get this process's PID and exit when it dies (:func:`hybridsa.runs.seeds.init_worker`):
    a ``kill -9`` of the eval would otherwise leave them blocked on the task queue for ever.
    """
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(
        max_workers=workers, mp_context=ctx, initializer=init_worker, initargs=(os.getpid(),)
    ) as pool:
        futures = [pool.submit(episode_row, *job) for job in jobs]
        try:
            for fut in as_completed(futures):
                yield fut.result()
        except BaseException:
            for fut in futures:
                fut.cancel()
            raise


#: The margin of the zero-regret printout: regret within 2 % of |V*| counts as none, the margin the README's
#: findings use for "no worse than" / "equal" against V* (docs/findings.yaml: "Margins: 2 % of |V*|").
ZERO_REGRET_MARGIN_REL = 0.02


def zero_regret_margin(summary: dict, domain: str | None = None, margin_rel: float = ZERO_REGRET_MARGIN_REL) -> str:
    """The margin of :func:`smallest_zero_regret_budget` in words, for its printout."""
    values = sorted(
        {
            abs(r["value"]) * margin_rel
            for r in summary.get("reference", [])
            if domain is None or r.get("domain", domain) == domain
        }
    )
    absolute = f" = {values[0]:.4g}" if len(values) == 1 else ""
    return f"regret < {margin_rel * 100:g} % of |V*|{absolute}, one-sided t-test at 5 %"


def smallest_zero_regret_budget(
    summary: dict, planner: str, domain: str | None = None, margin_rel: float = ZERO_REGRET_MARGIN_REL
):
    """The smallest budget of ``planner`` at which its regret is shown to be below the margin (None if none is).

    "Zero regret" is the README's non-inferiority rule ("How 'reproduced?' is decided";
    :func:`hybridsa.experiments.findings.point_verdict` with claim ``noninferior``): the planner is no
    worse than V* by more than ``margin_rel * |V*|`` when the one-sided test of ``H0: regret >= margin``
    rejects at 5 %. An interval that merely contains 0 is not evidence: two episodes with a regret of
    232 and an interval of +-1000 contain 0 too.

    The regret is V* - mean return with the interval of the planner's own returns: V* is exact, so
    only the planner's episode variance enters (the paired regret also carries the exact planner's).
    """
    budgets = []
    for r in summary["rows"]:
        if (
            r["planner"] != planner
            or "regret" not in r
            or "budget" not in r["setting"]
            or (domain is not None and r["domain"] != domain)
        ):
            continue
        margin = abs(r["reference_value"]) * margin_rel
        if not (
            margin > 0 and r["n"] >= 2 and math.isfinite(r["regret_ci95_low"]) and math.isfinite(r["regret_ci95_high"])
        ):
            continue  # no margin (V* = 0) or no interval: nothing can be shown
        # A - B = return - V* = -regret, so the regret interval [lo, hi] is [-hi, -lo] of A - B
        point = Point(r["setting"]["budget"], -r["regret"], -r["regret_ci95_high"], -r["regret_ci95_low"], r["n"])
        if point_verdict("noninferior", point, margin)[0] == YES:
            budgets.append(r["setting"]["budget"])
    return min(budgets) if budgets else None


def _with_prior(problem: Problem, prior) -> Problem:
    return replace(problem, prior=prior)


def _with_max_steps(problem: Problem, max_steps: int) -> Problem:
    return replace(problem, max_steps=min(problem.max_steps, max_steps))
