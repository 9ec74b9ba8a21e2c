"""The experiment loop behind ``eval/evaluate.py``: settings x planners x episodes -> results files."""

from __future__ import annotations

import itertools
import multiprocessing
import os
from dataclasses import replace
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

from hydra.utils import instantiate
from omegaconf import DictConfig, OmegaConf
from tqdm import tqdm

from hybridsa.experiments.figures import plot_summary
from hybridsa.experiments.results import (
    EpisodesFile,
    add_regret,
    atomic_write_text,
    episode_key,
    setting_json,
    summarise,
    write_summary,
)
from hybridsa.planners.exact import ExactSolver
from hybridsa.runs.episodes import run_episode
from hybridsa.runs.factory import build_planner, planner_belief, uses_budget
from hybridsa.runs.seeds import eval_episode_seed, init_worker
from hybridsa.runs.validate import parse_budget, validate_config
from hybridsa.types import Budget, Problem


def _budgets(pcfg: DictConfig, main_budgets: list, key: str) -> list:
    """The budgets a planner runs at: its own, the main planner's (budget None) or [None] (budgetless)."""
    if not uses_budget(pcfg):
        return [None]
    if pcfg.budget is None:
        return main_budgets
    return parse_budget(OmegaConf.to_container(pcfg.budget) if OmegaConf.is_list(pcfg.budget) else pcfg.budget,
                        f"{key}.budget")


def grid(cfg: DictConfig) -> list[dict]:
    """The swept settings: a list of ``{config.path: value}`` dicts (one empty dict if no sweep)."""
    sweep = OmegaConf.to_container(cfg.experiment.sweep)
    keys = list(sweep)
    return [dict(zip(keys, vals)) for vals in itertools.product(*(sweep[k] for k in keys))]


def grid_points(cfg: DictConfig):
    """Yield ``(point, config at that point, {short name: value})`` for every swept setting (:func:`grid`)."""
    for point in grid(cfg):
        root = cfg.copy()
        for path, value in point.items():
            OmegaConf.update(root, path, value, merge=False)
        yield point, root, {path.rsplit(".", 1)[-1]: value for path, value in point.items()}


def planner_rows(root: DictConfig) -> list[tuple[str, DictConfig, list]]:
    """The rows of an experiment at one point: ``(config key, planner config, budgets)``, the main planner first.

    Raises:
        ValueError: the main planner needs a budget and has none.
    """
    main_budgets = _budgets(root.planner, [None], "planner")
    if main_budgets == [None] and uses_budget(root.planner):
        raise ValueError("the main planner needs a budget (planner.budget=...)")
    planners = [("planner", root.planner)] + [(f"baselines.{k}", v) for k, v in root.baselines.items()]
    return [(key, pcfg, _budgets(pcfg, main_budgets, key)) for key, pcfg in planners]


def run(cfg: DictConfig, output_dir: str | os.PathLike) -> dict:
    """Run every (setting, planner, budget, episode) not already in ``episodes.csv``.

    Returns:
        the summary dict (also written to ``summary.json``); the figure goes beside it.
    """
    validate_config(cfg)
    out = Path(output_dir)
    out.mkdir(parents=True, exist_ok=True)
    check_fingerprint(cfg, out)
    episodes = EpisodesFile(out / "episodes.csv")
    exp = cfg.experiment.name
    jobs, references = [], []
    for point, pcfg_root, named in grid_points(cfg):
        if cfg.experiment.reference == "exact":
            problem = instantiate(pcfg_root.domain.factory)
            solver = ExactSolver(problem.model, problem.initial_state, problem.prior, problem.max_steps)
            references.append({"domain": pcfg_root.domain.name, "setting": named, "value": solver.value,
                               "entries": solver.num_entries})
        elif cfg.experiment.reference is not None:
            raise ValueError(f"experiment.reference must be null or 'exact', got {cfg.experiment.reference!r}")
        for key, pcfg, budgets in planner_rows(pcfg_root):
            for budget in budgets:
                setting = dict(named, **({"budget": budget} if budget is not None else {}))
                for i in range(cfg.eval.episodes):
                    seed = eval_episode_seed(cfg.eval.seed, i, named if cfg.eval.seed_per_setting else None)
                    if episode_key(pcfg.name, setting, seed) not in episodes.done:
                        jobs.append((exp, pcfg_root, pcfg, budget, setting, seed))
    if cfg.eval.interleave:  # seed-major (stable: planner order kept within a seed); see EvalSettings
        jobs.sort(key=lambda job: job[5])
    bar = tqdm(total=len(jobs), desc=exp, disable=not cfg.eval.progress or bool(os.environ.get("CI")), unit="ep")
    rows = (episode_row(*job) for job in jobs) if cfg.eval.workers <= 1 else _parallel_rows(jobs, cfg.eval.workers)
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
    write_summary(out / "summary.json", summary)
    plot_summary(summary, out / f"{exp}.png")
    return summary


def config_fingerprint(cfg: DictConfig) -> str:
    """The config with the keys that cannot change finished episodes removed, as sorted YAML.

    Episode counts, workers, progress bars, the interleave order and budget lists only add or skip (planner, setting,
    seed) rows, so a run may resume with other values; anything else (planner settings, domain
    parameters, seeds) would mix results of two experiments under the same keys.
    """
    c = OmegaConf.to_container(cfg, resolve=False)
    c.pop("hydra", None)
    for k in ("episodes", "workers", "progress", "interleave"):
        c.get("eval", {}).pop(k, None)
    for p in [c.get("planner", {}), *c.get("baselines", {}).values()]:
        p.pop("budget", None)
    c.get("experiment", {}).pop("sweep", None)
    c.get("experiment", {}).pop("plot", None)
    return OmegaConf.to_yaml(OmegaConf.create(c), sort_keys=True)


def check_fingerprint(cfg: DictConfig, out: Path) -> None:
    """Refuse to resume into a run directory that was written by a different experiment config."""
    path = out / "config_fingerprint.yaml"
    mine = config_fingerprint(cfg)
    if path.exists():
        theirs = path.read_text()
        if theirs != mine:
            import difflib
            diff = "".join(list(difflib.unified_diff(theirs.splitlines(True), mine.splitlines(True),
                                                     "finished episodes", "this run"))[:40])
            raise ValueError(f"{out} holds episodes of a different config; resuming would mix them. "
                             f"Use another hydra.run.dir, or delete the directory.\n{diff}")
    elif (out / "episodes.csv").exists() and (out / "episodes.csv").stat().st_size > 0:
        pass  # results from before fingerprints existed: accepted as they are
    else:
        atomic_write_text(path, mine)


_PROBLEMS: dict[str, Problem] = {}  # per process: domain config (YAML) -> built Problem


def episode_row(exp: str, root: DictConfig, pcfg: DictConfig, budget, setting: dict, seed: int,
                 max_steps: int | None = None) -> dict:
    """Run one episode and return its episodes.csv row (deterministic in ``seed`` alone).

    ``max_steps`` cuts the episode short (the smoke test, hybridsa/experiments/smoke.py): the planner is built for
    the problem as configured, and only the episode it acts in stops earlier.
    """
    key = OmegaConf.to_yaml(root.domain)
    problem = _PROBLEMS.get(key)
    if problem is None:
        problem = _PROBLEMS[key] = instantiate(root.domain.factory)
    planner = build_planner(pcfg, problem, seed=seed * 7919 + 1)
    if pcfg.belief is not None:
        problem = _with_prior(problem, planner_belief(pcfg, problem, seed=seed * 7919 + 2))
    if max_steps is not None:
        problem = _with_max_steps(problem, max_steps)
    res = run_episode(problem, planner, None if budget is None else Budget.of(budget), seed,
                      charge_belief_update=root.eval.equal_total_time)
    return {
        "experiment": exp, "domain": root.domain.name, "planner": pcfg.name,
        "belief": type(problem.prior).__name__, "setting": setting_json(setting), "seed": seed,
        "return": repr(res.ret), "steps": res.steps, "failed": res.failed,
        "mean_decision_seconds": repr(res.mean_decision_seconds), "simulations": repr(res.simulations),
        "engine": res.engine, "reinvigorations": res.reinvigorations, "deprivations": res.deprivations,
        "update_seconds": repr(res.update_seconds), "sampling_seconds": repr(res.sampling_seconds),
    }


def _parallel_rows(jobs: list, workers: int):
    """Yield rows as episodes finish in ``workers`` processes (spawned: safe with threads/torch)."""
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=init_worker) as pool:
        futures = [pool.submit(episode_row, *job) for job in jobs]
        try:
            for fut in as_completed(futures):
                yield fut.result()
        except BaseException:
            for fut in futures:
                fut.cancel()
            raise


def smallest_zero_regret_budget(summary: dict, planner: str, domain: str | None = None):
    """The smallest budget of ``planner`` whose regret interval contains 0 (None if none does).

    The interval is that of V* - mean return: V* is exact, so only the planner's own episode
    variance enters (the paired regret also carries the exact planner's, and is reported beside).
    """
    budgets = sorted(r["setting"]["budget"] for r in summary["rows"]
                     if r["planner"] == planner and "regret" in r and "budget" in r["setting"]
                     and (domain is None or r["domain"] == domain)
                     and r["regret_ci95_low"] <= 0.0 <= r["regret_ci95_high"])
    return budgets[0] if budgets else None


def _with_prior(problem: Problem, prior) -> Problem:
    return replace(problem, prior=prior)


def _with_max_steps(problem: Problem, max_steps: int) -> Problem:
    return replace(problem, max_steps=min(problem.max_steps, max_steps))
