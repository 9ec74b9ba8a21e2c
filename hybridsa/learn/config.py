"""Structured config schemas of ``train/train.py`` (registered in Hydra's ConfigStore).

conf/train.yaml composes ``domain/`` (shared with eval), ``net/`` and ``trainer/``; a misspelt key
or a wrong type fails at composition naming the key (e.g. ``trainer.iterations=abc``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING

from hybridsa.learn.features import FeatureSpec
from hybridsa.learn.nets import NetConfig
from hybridsa.planners.search.mcts import MCTSSettings
from hybridsa.runs.schema import DomainConfig, register_run_schemas
from hybridsa.runs.validate import ConfigError, rule, validate_config

RESUME_CHOICES = (False, True, "force")


def _search_default() -> MCTSSettings:
    return MCTSSettings(max_depth=10, exploration=20.0, selection="puct", final="visits")


@dataclass
class SubmititConfig:
    """Where ``trainer.executor=submitit`` runs self-play jobs (hybridsa/learn/executors.py).

    Attributes:
        cluster: ``local`` (a local subprocess per job), ``slurm`` (a SLURM array task per job), ``debug`` (in
            this process), or None (submitit's choice: SLURM where ``sbatch`` exists, else local).
        folder: where submitit keeps each job's pickled arguments and its logs (None: ``<run dir>/submitit``).
        timeout_min, slurm_partition, cpus_per_task, mem_gb, slurm_array_parallelism: handed to
            ``AutoExecutor.update_parameters`` (None: submitit's default).
    """

    cluster: str | None = field(default="local", metadata=rule(choices=("local", "slurm", "debug", None)))
    folder: str | None = None
    timeout_min: int = field(default=60, metadata=rule(ge=1))
    slurm_partition: str | None = None
    cpus_per_task: int = field(default=1, metadata=rule(ge=1))
    mem_gb: float | None = None
    slurm_array_parallelism: int | None = None


@dataclass
class TrainerConfig:
    """Iterations of generate -> train -> evaluate (conf/trainer/*.yaml).

    Attributes:
        iterations: total iterations (a resumed run continues up to this number).
        seed: seeds the net's initialisation, minibatches, held-out split and every episode.
        resume: false (a fresh run: an older run in the run directory is moved to ``archive/``
            first), true (continue the latest run of the run directory, refused where its config
            differs in a key outside :data:`hybridsa.learn.train_dir.RESUME_FREE_KEYS`, such as
            ``trainer.iterations``) or "force" (continue it with this config's values, the
            differences logged).  See :mod:`hybridsa.learn.train_dir`.
        workers: self-play/eval jobs per batch, each in its own worker process (0: one job, in the main process).
        executor: where the jobs run: ``processes`` (a local spawn pool) or ``submitit`` (locally or on SLURM, the
            same code; ``submitit``: :class:`SubmititConfig`).  The rows do not depend on it.
        targets: "exact" (exact solver tables, must fit), "selfplay" (search targets only) or
            "auto" (exact where the tree fits ``exact_max_entries``, plus self-play).
        exact_max_entries: size guard of the exact solver.
        heldout_fraction: share of the exact entries kept out of training (value-error metric).
        selfplay_episodes: self-play episodes per iteration (0: none).
        selfplay_budget: budget per self-play decision (int simulations or float seconds, as ``planner.budget``).
        value_target: search value target: "root", "return" or "mix" (see learn/data.py).
        relabel_exact: when the exact solver exists, label self-play beliefs with V* and the
            greedy Q* distribution instead of search statistics (self-play then picks the beliefs).
        exact_weight: with ``relabel_exact``, the weight w of the exact label in the target of a
            self-play belief: ``w * exact + (1 - w) * search`` for the value and the policy alike
            (1: exact labels only; 0: search statistics only, BetaZero's targets). The first
            iteration's rows (pure MCTS, no net yet) take the exact label whole.
        buffer_capacity, batch_size: replay buffer.
        updates_per_iteration, lr, weight_decay, policy_weight: AdamW training.
        eval_episodes, eval_budget: guided-search evaluation per iteration (0 episodes: none); the
            budget has the same type as ``selfplay_budget``. Where the exact solver exists, the
            exact policy plays the same worlds once, so the regret per iteration is paired.
        keep_checkpoints: iteration checkpoints kept (>= 2 leaves a fallback).
        histograms: write weight/prediction histograms to TensorBoard.
        progress: tqdm bars.
        search: engine settings of guided self-play/eval search (puct uses the policy head).
        rollout_steps, prior_mix: guided-search options (learn/guided.py).
        threads: torch threads of the training process.
        backend: search back end of the self-play searches (pure and guided), as eval's ``backend``.
        belief_at: which belief the net sees in guided self-play: "node" (each node's own) or "root"
            (the frozen-belief leaf, hybridsa/learn/root_leaf.py: compiled for every belief family).
    """

    iterations: int = field(default=6, metadata=rule(ge=1))
    seed: int = field(default=0, metadata=rule(ge=0))
    resume: Any = field(default=False, metadata=rule(choices=RESUME_CHOICES))
    workers: int = field(default=0, metadata=rule(ge=0))
    executor: str = field(default="processes", metadata=rule(choices=("processes", "submitit")))
    submitit: SubmititConfig = field(default_factory=SubmititConfig)
    targets: str = field(default="auto", metadata=rule(choices=("exact", "selfplay", "auto")))
    exact_max_entries: int = field(default=200_000, metadata=rule(ge=1))
    heldout_fraction: float = field(default=0.2, metadata=rule(ge=0, lt=1))
    selfplay_episodes: int = field(default=8, metadata=rule(ge=0))
    selfplay_budget: Any = field(default=100, metadata=rule(budget=True))
    value_target: str = field(default="root", metadata=rule(choices=("root", "return", "mix")))
    relabel_exact: bool = True
    exact_weight: float = field(default=1.0, metadata=rule(ge=0, le=1))
    buffer_capacity: int = field(default=20_000, metadata=rule(ge=1))
    batch_size: int = field(default=128, metadata=rule(ge=1))
    updates_per_iteration: int = field(default=300, metadata=rule(ge=0))
    lr: float = field(default=3e-3, metadata=rule(gt=0))
    weight_decay: float = field(default=1e-4, metadata=rule(ge=0))
    policy_weight: float = field(default=1.0, metadata=rule(ge=0))
    eval_episodes: int = field(default=20, metadata=rule(ge=0))
    eval_budget: Any = field(default=30, metadata=rule(budget=True))
    keep_checkpoints: int = field(default=2, metadata=rule(ge=1))
    histograms: bool = True
    progress: bool = True
    search: MCTSSettings = field(default_factory=_search_default)
    rollout_steps: int = field(default=0, metadata=rule(ge=0))
    prior_mix: float = field(default=0.1, metadata=rule(ge=0, le=1))
    threads: int = field(default=1, metadata=rule(ge=1))
    backend: str = field(default="auto", metadata=rule(choices=("auto", "python", "compiled")))
    belief_at: str = field(default="node", metadata=rule(choices=("node", "root")))


@dataclass
class TrainConfig:
    domain: DomainConfig = MISSING
    net: NetConfig = field(default_factory=NetConfig)
    features: FeatureSpec = field(default_factory=FeatureSpec)
    trainer: TrainerConfig = field(default_factory=TrainerConfig)


def validate_train_config(cfg) -> None:
    """:func:`~hybridsa.runs.validate.validate_config` plus the rules its metadata cannot say.

    ``trainer.resume`` must be exactly false, true or "force": the ``choices`` rule compares with
    ``==``, which lets 1 and 0 pass as true and false.

    Raises:
        ConfigError: the first broken rule, naming the key.
    """
    validate_config(cfg)
    resume = cfg.trainer.resume
    if not (isinstance(resume, bool) or resume == "force"):
        raise ConfigError(f"trainer.resume: {resume!r} is not one of {list(RESUME_CHOICES)}")


def register_train_configs() -> None:
    """Register the schemas named in conf/train.yaml, conf/net/*.yaml and conf/trainer/*.yaml."""
    register_run_schemas()  # the shared domain_schema
    cs = ConfigStore.instance()
    cs.store(name="train_schema", node=TrainConfig)
    cs.store(group="net", name="net_schema", node=NetConfig)
    cs.store(group="trainer", name="trainer_schema", node=TrainerConfig)
