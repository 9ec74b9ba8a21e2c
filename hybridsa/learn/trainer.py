"""The training loop of ``train/train.py``: iterations of generate -> train -> evaluate.

* **generate**: at the start, the exact solver's belief-tree table where it fits (a held-out
  share kept apart); each iteration, self-play episodes (pure MCTS before any training, guided
  search after) whose root statistics — where the exact solver exists mixed with the exact labels
  of the beliefs they visit, ``exact_weight * exact + (1 - exact_weight) * search`` — go into the
  replay buffer (BetaZero-style policy iteration: search with the current net, retrain, repeat).
* **train**: AdamW minibatches from the buffer; loss = MSE of the normalised value + weight x
  cross-entropy of the policy head against the target distribution.
* **evaluate**: value error against exact V* on the held-out beliefs and on the whole exact table,
  guided-search return on fixed evaluation worlds (common random numbers across iterations),
  the regret against V* and, paired on the same worlds, against the exact policy, simulations/s.

Each iteration ends with an atomic, checksummed checkpoint (``checkpoints/iter_NNNN.pt`` plus
``checkpoint.pt`` for eval) holding the net, optimizer, buffer, held-out set, iteration and the
numpy/random/torch RNG states, so ``trainer.resume=true`` after a kill continues to the same
result as an uninterrupted run.  TensorBoard events go to ``<run dir>/tb``, and the same scalars,
one JSON line per iteration, to ``<run dir>/metrics.jsonl``.

Runs (see :mod:`hybridsa.learn.train_dir`): each run has an id in its checkpoints' meta; pruning and
resume are keyed by it; a fresh run into a directory holding an older run moves that one to
``archive/<id>/`` first; a resume with other hyperparameters is refused unless
``trainer.resume=force``; a resume of a run that already has ``trainer.iterations`` iterations
does nothing.  Identical runs write byte-identical checkpoints (no times or paths in the payload,
the replay buffer's unfilled rows zeroed).
"""

from __future__ import annotations

import dataclasses
import json
import logging
import math
import os
import random
import time
from pathlib import Path

import numpy as np
import torch
from hydra.utils import instantiate
from omegaconf import DictConfig, OmegaConf
from torch.utils.tensorboard import SummaryWriter
from tqdm import tqdm

from hybridsa.learn import train_dir
from hybridsa.learn.checkpoint import CheckpointError, iteration_path, latest_valid, prune, run_id_of, save_checkpoint
from hybridsa.learn.config import validate_train_config
from hybridsa.learn.data import (
    buffer_state,
    exact_targets,
    greedy_distribution,
    make_buffer,
    search_targets,
    split_heldout,
)
from hybridsa.learn.executors import JobRunner
from hybridsa.learn.features import FeatureEncoder, FeatureSpec
from hybridsa.learn.nets import BeliefNet, NetConfig
from hybridsa.learn.selfplay import run_jobs, split_seeds
from hybridsa.planners.solvers.exact import ExactPlanner, ExactTooLarge, NotExplicit
from hybridsa.runs.episodes import run_episode
from hybridsa.runs.intervals import t_interval
from hybridsa.runs.seeds import training_episode_seed as episode_seed

log = logging.getLogger(__name__)
EVAL_STREAM = 1_000_003  # the iteration slot of evaluation seeds: the same worlds every iteration


def _rng_state(np_rng: np.random.Generator) -> dict:
    return {"numpy": np_rng.bit_generator.state, "random": random.getstate(), "torch": torch.get_rng_state()}


def _set_rng_state(np_rng: np.random.Generator, state: dict) -> None:
    np_rng.bit_generator.state = state["numpy"]
    random.setstate(state["random"])
    torch.set_rng_state(state["torch"])


class Trainer:
    """Holds the state of one training run (see module docstring).

    Args:
        cfg: a composed conf/train.yaml (TrainConfig).
        output_dir: the run directory (checkpoints/, tb/, checkpoint.pt).

    Building one writes nothing: a bad config, or a resume refused for another config, fails here
    (``ConfigError``) before :meth:`run` archives an older run or writes a file.

    Attributes:
        run_id: this run's id (a resumed run keeps its own).
        already_done: a resumed run that already has ``trainer.iterations`` iterations (run() does nothing).
    """

    def __init__(self, cfg: DictConfig, output_dir: str | os.PathLike):
        validate_train_config(cfg)
        self.cfg, self.tc = cfg, cfg.trainer
        self._runner: JobRunner | None = None  # self-play's workers, made at the first batch, closed by run()
        self.out = Path(output_dir)
        self.ckdir = self.out / "checkpoints"
        torch.set_num_threads(max(1, int(self.tc.threads)))
        self.problem = instantiate(cfg.domain.factory)
        p = self.problem
        search = OmegaConf.to_container(self.tc.search)
        self.search = {k: v for k, v in search.items() if k != "seed"}
        togo_start = p.max_steps if p.finite_horizon else self.search["max_depth"]
        self.spec = FeatureSpec(**OmegaConf.to_container(cfg.features))
        if self.spec.max_togo is None:  # the one-hot spans the whole horizon (no two steps-to-go share a slot)
            self.spec = dataclasses.replace(self.spec, max_togo=max(1, int(togo_start)))
        self.encoder = FeatureEncoder(p.model, p.prior, self.spec, p.initial_state)
        self.meta = {
            "format": 1,
            "domain": p.name,
            "domain_config": cfg.domain.name,
            "feature_size": self.encoder.size,
            "num_actions": p.model.num_actions,
            "belief_type": self.encoder.belief_type,
            "features": dataclasses.asdict(self.spec),
            "net": OmegaConf.to_container(cfg.net),
            "initial_state": p.initial_state,
            "finite_horizon": p.finite_horizon,
            "max_steps": p.max_steps,
            "togo_start": togo_start,
            # the problem's scalar parameters (Ch.6: n_t, sigma, ...): a net is refused where they differ
            "problem_info": {k: v for k, v in p.info.items() if isinstance(v, (bool, int, float, str))},
            # how the targets were made, so that an exported net says how to use it (belief_at=root nets are
            # meant for the frozen-belief leaf; value_target says what the value head estimates)
            "trained_with": {
                "targets": str(self.tc.targets),
                "belief_at": str(self.tc.belief_at),
                "value_target": str(self.tc.value_target),
                "search": self.search,
            },
        }
        self.solver = None
        self.heldout = None
        self.table = None  # every exact entry (train and held-out): the table-wide value error
        self._exact_returns = None  # the exact policy's returns on the evaluation worlds (lazily)
        self.run_id: str | None = None
        self._archive: tuple[bool, str | None] = (False, None)  # (an older run to move away?, its id)
        self._fresh()
        if self.tc.resume:  # True or "force"
            self._resume()
        if self.run_id is None:  # a fresh run, or a resume that found no valid checkpoint
            self._new_run()
        self.meta["run_id"] = self.run_id
        self.already_done = self.iteration >= int(self.tc.iterations)

    # ----- state -----
    def _fresh(self) -> None:
        tc = self.tc
        self.np_rng = np.random.default_rng(tc.seed)
        random.seed(tc.seed)
        torch.manual_seed(tc.seed)
        self.net = BeliefNet(self.encoder.size, self.problem.model.num_actions, NetConfig(**self.meta["net"]))
        self.opt = torch.optim.AdamW(self.net.parameters(), lr=tc.lr, weight_decay=tc.weight_decay)
        self.buffer = make_buffer(tc.buffer_capacity, tc.batch_size)
        self.iteration, self.normalised, self.trained = 0, False, False
        self._exact_tables()

    def _exact_tables(self) -> None:
        """Exact targets into the buffer (held-out split kept apart); sets self.solver."""
        tc = self.tc  # trainer.targets was checked by validate_train_config (a choices rule)
        if tc.targets == "selfplay":
            return
        try:
            td, self.solver = exact_targets(self.problem, self.encoder, max_entries=tc.exact_max_entries)
        except NotExplicit as err:  # a generative model (Tag, RockSample): "auto" trains on self-play targets
            msg = f"no exact targets for {self.problem.name}: {err}"
            if tc.targets == "exact":
                raise NotExplicit(msg + "; use trainer.targets=selfplay or auto") from err
            log.warning("%s; training on self-play targets", msg)
            return
        except ExactTooLarge as err:
            if tc.targets == "exact":
                raise
            log.warning("no exact targets for %s: %s", self.problem.name, err)
            return
        self.table = td
        train, self.heldout = split_heldout(td, tc.heldout_fraction, self.np_rng)
        self.buffer.extend(train)
        log.info(
            "exact targets: %d entries (%d held out), V*=%.4f",
            td.batch_size[0],
            self.heldout.batch_size[0],
            self.solver.value,
        )

    def _new_run(self) -> None:
        """Take the next run id; an older run found here is archived by :meth:`run` (not here: nothing is
        written before the config and the problem have passed every check)."""
        previous = train_dir.current_run_id(self.out)
        self._archive = (train_dir.has_run_files(self.out), previous)
        self.run_id = train_dir.next_run_id(self.out, previous)

    def payload(self) -> dict:
        """Everything a resume needs.  No wall-clock times or paths: identical runs give identical bytes."""
        return {
            "meta": self.meta,
            "net": self.net.state_dict(),
            "optimizer": self.opt.state_dict(),
            "buffer": buffer_state(self.buffer),
            "heldout": None if self.heldout is None else self.heldout.to_dict(),
            "iteration": self.iteration,
            "normalised": self.normalised,
            "trained": self.trained,
            "rng": _rng_state(self.np_rng),
            "config": OmegaConf.to_container(self.cfg),
        }

    def _resume(self) -> None:
        """Continue the latest run of the directory: the run of the newest valid iteration checkpoint
        (see :mod:`hybridsa.learn.train_dir`), from that file, with its run id.

        Raises:
            ConfigError: its stored config differs in a key outside ``train_dir.RESUME_FREE_KEYS`` and
                ``trainer.resume`` is not "force" (every differing key is named).
            CheckpointError: it was trained on another domain or feature size.
        """
        found = latest_valid(self.ckdir)
        if found is None:
            log.warning(
                "trainer.resume=%s but no valid checkpoint in %s: starting a fresh run", self.tc.resume, self.ckdir
            )
            return
        path, pl = found
        rid = run_id_of(pl)
        train_dir.check_resume_config(
            pl.get("config"),
            OmegaConf.to_container(self.cfg),
            force=self.tc.resume == "force",
            rid=rid,
            where=str(path),
        )
        if pl["meta"]["domain"] != self.meta["domain"] or pl["meta"]["feature_size"] != self.meta["feature_size"]:
            raise CheckpointError(
                f"cannot resume from {str(path)!r}: trained on domain {pl['meta']['domain']!r} "
                f"(feature size {pl['meta']['feature_size']}), this run is {self.meta['domain']!r} "
                f"(feature size {self.meta['feature_size']})"
            )
        self.net.load_state_dict(pl["net"])
        self.opt.load_state_dict(pl["optimizer"])
        for group in self.opt.param_groups:  # the saved groups hold the saved lr: trainer.resume=force changes it
            group["lr"], group["weight_decay"] = self.tc.lr, self.tc.weight_decay
        self.buffer = make_buffer(self.tc.buffer_capacity, self.tc.batch_size)
        # likewise the saved state holds the saved minibatch size
        self.buffer.load_state_dict({**pl["buffer"], "_batch_size": int(self.tc.batch_size)})
        if pl["heldout"] is not None:
            from tensordict import TensorDict

            h = pl["heldout"]
            self.heldout = TensorDict(h, batch_size=[len(h["value"])])
        self.iteration, self.normalised, self.trained = pl["iteration"], pl["normalised"], pl["trained"]
        _set_rng_state(self.np_rng, pl["rng"])
        self.run_id = rid
        log.info("resumed run %s from %s at iteration %d", rid, path, self.iteration)

    def _submitit(self) -> dict | None:
        """``trainer.submitit`` as plain data, its folder defaulting to ``<run dir>/submitit``."""
        if self.tc.executor != "submitit":
            return None
        cfg = dict(OmegaConf.to_container(OmegaConf.structured(self.tc.submitit)))
        cfg["folder"] = cfg.get("folder") or str(self.out / "submitit")
        return cfg

    def _net_payload(self) -> dict | None:
        return (
            {"meta": self.meta, "net": {k: v.clone() for k, v in self.net.state_dict().items()}}
            if self.trained
            else None
        )

    # ----- the three phases -----
    def generate(self, it: int) -> dict:
        tc = self.tc
        if tc.selfplay_episodes <= 0:
            return {}
        seeds = [
            (episode_seed(tc.seed, it, k, 0), episode_seed(tc.seed, it, k, 1)) for k in range(tc.selfplay_episodes)
        ]
        res = self._episodes(seeds, tc.selfplay_budget)
        rows = [r for part in res for r in part["rows"]]
        td = search_targets(rows, tc.value_target)
        if td is not None and self.solver is not None and tc.relabel_exact:
            # Before any training the search is pure MCTS, depth-capped with random rollouts: its root
            # values estimate another quantity than V (Tiger-40: about -75 against V* = 16.7), so its
            # rows take the exact label whole; the net's own searches are mixed at exact_weight.
            self._relabel(td, rows, 1.0 if not self.trained else float(tc.exact_weight))
        if td is not None:
            self.buffer.extend(td)
        rets = [x for part in res for x in part["returns"]]
        return {"selfplay/return_mean": float(np.mean(rets)), "selfplay/decisions": len(rows)}

    def _relabel(self, td, rows, w: float) -> None:
        """``w * exact + (1 - w) * search`` for every row the exact tree holds (in place)."""
        H, solver = self.problem.max_steps, self.solver
        for i, r in enumerate(rows):
            if r["key"] is None:
                continue
            togo, s, bkey = r["key"]
            j = solver.layers[H - togo].get((s, bkey)) if 0 <= H - togo < len(solver.layers) else None
            if j is None:
                continue
            node = solver.nodes[H - togo][j]
            if node.q is None or not node.edges:
                continue
            exact_pol = torch.as_tensor(greedy_distribution(node.q, r["mask"]), dtype=torch.float32)
            td["value"][i] = w * node.value + (1.0 - w) * td["value"][i]
            td["policy"][i] = w * exact_pol + (1.0 - w) * td["policy"][i]

    def _episodes(self, seeds, budget) -> list[dict]:
        tc = self.tc
        job = {
            "domain_factory": OmegaConf.to_container(self.cfg.domain.factory),
            "settings": self.search,
            "payload": self._net_payload(),
            "feature_spec": self.meta["features"],
            "budget": budget,
            "rollout_steps": tc.rollout_steps,
            "prior_mix": tc.prior_mix,
            "backend": tc.backend,
            "belief_at": tc.belief_at,
        }
        if self._runner is None:  # one pool for the whole run: a spawn worker's start-up is seconds
            self._runner = JobRunner(tc.workers, tc.executor, self._submitit())
        parts = split_seeds(seeds, max(tc.workers, 1))
        return run_jobs([{**job, "seeds": part} for part in parts], tc.workers, runner=self._runner)

    def train_step_block(self) -> dict:
        tc = self.tc
        if len(self.buffer) == 0:
            return {}
        if not self.normalised:
            self.net.set_value_normalisation(self.buffer[: len(self.buffer)]["value"])
            self.normalised = True
        self.net.train()
        tot = {"loss/value": 0.0, "loss/policy": 0.0, "loss/total": 0.0}
        bar = tqdm(range(tc.updates_per_iteration), desc="train", leave=False, disable=not tc.progress)
        for _ in bar:
            b = self.buffer.sample()
            v, logits = self.net(b["features"], b["mask"])
            vt = (b["value"] - self.net.value_loc) / self.net.value_scale
            lv = torch.mean((v - vt) ** 2)
            lp = -(b["policy"] * torch.log_softmax(logits, -1)).sum(-1).mean()
            loss = lv + tc.policy_weight * lp
            self.opt.zero_grad()
            loss.backward()
            self.opt.step()
            tot["loss/value"] += lv.item()
            tot["loss/policy"] += lp.item()
            tot["loss/total"] += loss.item()
        self.net.eval()
        self.trained = True
        n = max(tc.updates_per_iteration, 1)
        return {k: v / n for k, v in tot.items()}

    def heldout_error(self) -> dict:
        if self.heldout is None or self.heldout.batch_size[0] == 0:
            return {}
        with torch.no_grad():
            pred = self.net.value(self.heldout["features"])
            _, logits = self.net(self.heldout["features"], self.heldout["mask"])
            table_err = self.net.value(self.table["features"]) - self.table["value"]
        err = pred - self.heldout["value"]
        agree = (self.heldout["policy"].gather(1, logits.argmax(1, keepdim=True)) > 0).float().mean()
        self._heldout_pred = pred
        return {
            "value_error/heldout_rmse": float(torch.sqrt((err**2).mean())),
            "value_error/heldout_mae": float(err.abs().mean()),
            "value_error/table_rmse": float(torch.sqrt((table_err**2).mean())),
            "policy/heldout_greedy_optimal": float(agree),
        }

    def evaluate(self) -> dict:
        tc = self.tc
        if tc.eval_episodes <= 0 or not self.trained:
            return {}
        seeds = [
            (episode_seed(tc.seed, EVAL_STREAM, k, 0), episode_seed(tc.seed, EVAL_STREAM, k, 1))
            for k in range(tc.eval_episodes)
        ]
        res = self._episodes(seeds, tc.eval_budget)
        rets = np.array([x for part in res for x in part["returns"]])
        sims, secs = sum(p["simulations"] for p in res), sum(p["seconds"] for p in res)
        out = {
            "eval/return_mean": float(rets.mean()),
            "eval/return_sem": float(rets.std(ddof=1) / math.sqrt(len(rets))) if len(rets) > 1 else 0.0,
            "search/simulations_per_s": sims / secs if secs > 0 else float("nan"),
        }
        if self.solver is not None:
            out.update(self._regret(rets, seeds))
        return out

    def _regret(self, rets: np.ndarray, seeds) -> dict:
        """Regret against V* and, paired on the same worlds, against the exact policy's returns."""
        if self._exact_returns is None or len(self._exact_returns) != len(rets):
            planner = ExactPlanner(self.problem.model, self.problem.max_steps)
            planner.solver = self.solver  # the same model, start and horizon: no second solve
            self._exact_returns = np.array([run_episode(self.problem, planner, None, w).ret for w, _ in seeds])
        d = self._exact_returns - rets
        _, low, high = t_interval(d)
        half = (high - low) / 2  # the 95 % half-width (nan for one pair)
        v = self.solver.value
        return {
            "eval/exact_value": v,
            "eval/exact_return_mean": float(self._exact_returns.mean()),
            "eval/regret_vs_vstar": v - float(rets.mean()),
            "eval/regret_paired": float(d.mean()),
            "eval/regret_paired_ci95": half,
            "eval/regret_paired_share_of_vstar": float(d.mean()) / abs(v) if v else float("nan"),
        }

    # ----- the loop -----
    def run(self) -> dict:
        """Iterate up to ``trainer.iterations``; returns the last iteration's metrics ({} when already done)."""
        tc = self.tc
        if self.already_done:
            log.info(
                "run %s in %s already has %d iterations (trainer.iterations=%d): nothing to do",
                self.run_id,
                self.out,
                self.iteration,
                tc.iterations,
            )
            return {}
        older, older_id = self._archive
        if older:
            train_dir.archive_run(self.out, older_id)
            self._archive = (False, None)
        writer = SummaryWriter(str(self.out / "tb"), purge_step=self.iteration if self.iteration else None)
        metrics: dict = {}
        try:
            bar = tqdm(
                range(self.iteration, tc.iterations),
                desc="iterations",
                disable=not tc.progress,
                initial=self.iteration,
                total=tc.iterations,
            )
            for it in bar:
                t0 = time.perf_counter()
                metrics = {}
                metrics.update(self.generate(it))
                metrics.update(self.train_step_block())
                metrics.update(self.heldout_error())
                metrics.update(self.evaluate())
                metrics["buffer/size"] = len(self.buffer)
                metrics["time/iteration_s"] = time.perf_counter() - t0
                for k, v in metrics.items():
                    writer.add_scalar(k, v, it)
                self._log_json(it, metrics)
                if tc.histograms:
                    for name, p in self.net.named_parameters():
                        writer.add_histogram(f"weights/{name}", p.detach(), it)
                    if getattr(self, "_heldout_pred", None) is not None:
                        writer.add_histogram("heldout/predicted_value", self._heldout_pred, it)
                writer.flush()
                self.iteration = it + 1
                self.checkpoint()
                bar.set_postfix(
                    {
                        k.split("/")[-1]: round(v, 3)
                        for k, v in metrics.items()
                        if k in ("loss/total", "value_error/heldout_rmse", "eval/return_mean")
                    }
                )
        finally:
            writer.close()
            if self._runner is not None:
                self._runner.close()
                self._runner = None
        return metrics

    def _log_json(self, it: int, metrics: dict) -> None:
        """Append the iteration's scalars to metrics.jsonl (lines of iterations >= ``it`` from a run
        cut short are dropped first, so a resumed run leaves one line per iteration)."""
        path = self.out / "metrics.jsonl"
        lines = path.read_text().splitlines() if path.is_file() else []
        lines = [ln for ln in lines if ln.strip() and json.loads(ln)["iteration"] < it]
        lines.append(json.dumps({"iteration": it, **{k: float(v) for k, v in metrics.items()}}))
        tmp = path.with_name(".metrics.jsonl.tmp")
        tmp.write_text("\n".join(lines) + "\n")
        os.replace(tmp, path)

    def checkpoint(self) -> Path:
        pl = self.payload()
        save_checkpoint(iteration_path(self.ckdir, self.iteration), pl)
        prune(self.ckdir, self.tc.keep_checkpoints, self.run_id)
        return save_checkpoint(self.out / "checkpoint.pt", pl)


def train(cfg: DictConfig, output_dir: str | os.PathLike) -> dict:
    """Run (or resume) a training run into ``output_dir``.

    Returns:
        the last iteration's metrics, plus ``iteration`` (the run's iterations now), ``run_id`` and
        ``already_done`` (True: a resumed run that already had ``trainer.iterations``; nothing ran).

    Raises:
        ConfigError: a bad config or a refused resume, before anything is written.
    """
    logging.getLogger("torchrl").setLevel(logging.WARNING)
    tr = Trainer(cfg, output_dir)
    metrics = tr.run()
    metrics.update(iteration=tr.iteration, run_id=tr.run_id, already_done=tr.already_done)
    return metrics
