"""The experiment smoke run: one short episode of every row of every ``conf/experiment/*.yaml``.

A config test that only composes an experiment does not build or run its planners, so a row that crashes in its
first decision (a kernel that fails to type, a checkpoint that is not there) went unseen.  :func:`smoke_experiment`
runs each row as ``eval/evaluate.py`` does (:func:`hybridsa.experiments.run.episode_row`), at a tiny budget and for a
few decisions, first on the engine ``backend=auto`` picks, then on ``backend=python`` for every row that ran
compiled.  A crash names the experiment, the row and the back end.  An experiment on the user's own ``.pomdp`` file
(``domain.factory.path`` left for the command line, ``experiment=pomdp_file``) runs on the bundled Tiger file
(:data:`SMOKE_FILE`), and a row that its size guard skips on the problem (hybridsa/planners/make.py, ``guarded``)
is skipped here too.

    python -m hybridsa.experiments.smoke [NAME ...]     # every experiment when no name is given
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass
from pathlib import Path

from hydra import compose, initialize_config_dir
from omegaconf import DictConfig, OmegaConf

from hybridsa.experiments.config import register_configs
from hybridsa.experiments.grid import grid_points, planner_rows
from hybridsa.experiments.run import episode_row, runnable_rows
from hybridsa.runs.schema import REPO_ROOT
from hybridsa.runs.validate import validate_config

CONF_DIR = REPO_ROOT / "conf"
#: the smoke budgets: an int budget (simulations) becomes SIMULATIONS, a seconds budget SECONDS
SIMULATIONS, SECONDS = 4, 0.002
#: decisions per smoke episode
DECISIONS = 3
#: the file an experiment whose ``domain.factory.path`` is left missing runs on
SMOKE_FILE = "bundled:tiger.pomdp"


class SmokeFailure(RuntimeError):
    """A row of an experiment crashed; the message names the experiment, the row and the back end."""


@dataclass(frozen=True)
class SmokeRow:
    experiment: str
    row: str  #: the config key (``planner``, ``baselines.<name>``)
    planner: str  #: its results label
    backend: str  #: the back end asked for (auto, python)
    engine: str  #: the engine that ran (episodes.csv's ``engine`` column)
    seconds: float


def experiment_names(conf_dir: Path = CONF_DIR) -> list[str]:
    """Every experiment config, sorted: the stems of ``conf/experiment/*.yaml``."""
    return sorted(p.stem for p in (Path(conf_dir) / "experiment").glob("*.yaml"))


def compose_experiment(name: str, overrides: tuple[str, ...] = ()) -> DictConfig:
    """The eval config of ``experiment=name`` with ``overrides``, validated as ``eval/evaluate.py`` does.

    A ``domain.factory.path`` that neither the experiment nor ``overrides`` sets becomes :data:`SMOKE_FILE`.
    """
    register_configs()
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        cfg = compose("eval", overrides=[f"experiment={name}", *overrides])
        factory = cfg.domain.factory
        if OmegaConf.is_missing(factory, "path"):
            cfg = compose("eval", overrides=[f"experiment={name}", *overrides, f"domain.factory.path={SMOKE_FILE}"])
    validate_config(cfg)
    return cfg


def _tiny(budget):
    """The smoke budget of a row's first budget, of the same kind (None: a budgetless row)."""
    if budget is None:
        return None
    return SIMULATIONS if isinstance(budget, int) else SECONDS


def needs_net(cfg: DictConfig) -> bool:
    """Whether a row of ``cfg`` (its first swept point) loads the run's ``checkpoint`` (guided search, net policies)."""
    _, root, _ = next(iter(grid_points(cfg)))
    return any("checkpoint" in (pcfg.factory or {}) for _, pcfg, _ in planner_rows(root))


def smoke_experiment(
    name: str, overrides: tuple[str, ...] = (), decisions: int = DECISIONS, seed: int = 0
) -> list[SmokeRow]:
    """Run one ``decisions``-step episode of every row of experiment ``name`` (its first swept point).

    Each row runs on ``backend=auto``, and again on ``backend=python`` when auto ran it compiled.
    ``overrides`` are Hydra overrides of the experiment (a test's ``checkpoint=PATH``).

    Raises:
        SmokeFailure: a row raised; the message names the experiment, the row and the back end, and the
            original error is chained.
    """
    done = []
    compiled_rows = None
    for backend in ("auto", "python"):
        cfg = compose_experiment(name, (*overrides, f"backend={backend}"))
        _, root, named = next(iter(grid_points(cfg)))
        for key, pcfg, budgets in runnable_rows(root)[0]:
            if compiled_rows is not None and key not in compiled_rows:
                continue  # on python: only the rows that auto lowered
            budget = _tiny(budgets[0])
            setting = dict(named, **({"budget": budget} if budget is not None else {}))
            t0 = time.perf_counter()
            try:
                row = episode_row(name, root, pcfg, budget, setting, seed, max_steps=decisions)
            except Exception as err:
                raise SmokeFailure(
                    f"experiment {name!r}, row {key} (planner {pcfg.name!r}), backend={backend}: "
                    f"{type(err).__name__}: {err}"
                ) from err
            done.append(SmokeRow(name, key, pcfg.name, backend, row["engine"], time.perf_counter() - t0))
        if compiled_rows is None:
            compiled_rows = {r.row for r in done if r.engine == "compiled"}
    return done


def main(argv: list[str] | None = None) -> int:
    names = (sys.argv[1:] if argv is None else argv) or experiment_names()
    failed = 0
    for name in names:
        try:
            rows = smoke_experiment(name)
        except SmokeFailure as err:
            print(f"FAIL {err}")
            failed += 1
            continue
        for r in rows:
            print(f"ok   {r.experiment:42s} {r.row:32s} {r.backend:6s} {r.engine:8s} {r.seconds:6.2f} s")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
