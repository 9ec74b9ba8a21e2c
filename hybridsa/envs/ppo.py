"""A model-free baseline: PPO with torchrl's own objectives on :class:`BeliefEnv` (issue #18).

The agent sees what a planner sees (the belief features of :class:`BeliefEnv`, here
:class:`BatchedBeliefEnv`: copies stepped together) and learns a policy by clipped PPO:
torchrl's ``Collector`` (0.15's name for the sync collector), ``GAE`` and ``ClipPPOLoss``, a
``ProbabilisticActor`` over a ``MaskedCategorical`` (illegal actions get probability 0).
After training, :func:`ppo_policy` plays the actor's most probable legal action: a fixed policy,
a budgetless planner row of the scoreboard.

Checkpoints go through :func:`hybridsa.learn.checkpoint.save_checkpoint` (atomic, checksummed).
Payload: ``kind = "ppo"``, the problem name, the feature spec, the layer sizes, the actor's
``state_dict`` and the training record (frames, seconds, mean return per batch).
"""

from __future__ import annotations

import logging
import time
from dataclasses import asdict, dataclass

import numpy as np
import torch
from torch import nn

from hybridsa.envs.batched_env import BatchedBeliefEnv
from hybridsa.learn.checkpoint import CheckpointError, load_checkpoint, save_checkpoint
from hybridsa.learn.features import FeatureEncoder, FeatureSpec
from hybridsa.planners.make import budgetless
from hybridsa.types import PlanResult, Problem


@dataclass
class PPOConfig:
    """PPO settings (defaults sized for minutes on one CPU core).

    Attributes:
        frames: environment steps in total.
        frames_per_batch: steps collected per update (over all copies).
        n_envs: episodes stepped together (one torchrl step for all: its overhead is per step).
        epochs / minibatch: passes over each batch and minibatch size.
        lr, clip, entropy, gae_lambda: the usual PPO constants; gamma is the domain's discount.
        hidden: widths of the actor's and the critic's hidden layers.
        max_togo: steps-to-go cap of the features (None: the problem's horizon).
    """

    frames: int = 100_000
    frames_per_batch: int = 2_000
    n_envs: int = 16
    epochs: int = 4
    minibatch: int = 250
    lr: float = 3e-4
    clip: float = 0.2
    entropy: float = 0.01
    gae_lambda: float = 0.95
    hidden: tuple = (64, 64)
    max_togo: int | None = None

    def __post_init__(self):
        if self.frames < self.frames_per_batch or self.frames_per_batch < self.minibatch or self.minibatch < 1:
            raise ValueError(
                f"PPOConfig needs frames >= frames_per_batch >= minibatch >= 1, got {self.frames}, "
                f"{self.frames_per_batch}, {self.minibatch}"
            )
        self.hidden = tuple(int(h) for h in self.hidden)


def mlp(d_in: int, hidden: tuple, d_out: int) -> nn.Sequential:
    """Tanh MLP ``(.., d_in) -> (.., d_out)``."""
    layers, d = [], d_in
    for h in hidden:
        layers += [nn.Linear(d, h), nn.Tanh()]
        d = h
    layers.append(nn.Linear(d, d_out))
    return nn.Sequential(*layers)


def _spec(problem: Problem, cfg: PPOConfig) -> FeatureSpec:
    return FeatureSpec(max_togo=cfg.max_togo or problem.max_steps)


def train_ppo(problem: Problem, cfg: PPOConfig | None = None, seed: int = 0, path=None, log=print) -> dict:
    """Train PPO on ``BatchedBeliefEnv(problem, cfg.n_envs)``; returns the checkpoint payload (and writes it to ``path``).

    The record ``train`` holds ``frames``, ``seconds`` (wall time of the whole loop) and
    ``batch_return``: the mean undiscounted reward per step of each collected batch.
    """
    from tensordict.nn import TensorDictModule
    from torchrl.collectors import Collector
    from torchrl.modules import MaskedCategorical, ProbabilisticActor, ValueOperator
    from torchrl.objectives import ClipPPOLoss
    from torchrl.objectives.value import GAE

    logging.getLogger("torchrl").setLevel(logging.WARNING)
    cfg = cfg or PPOConfig()
    torch.manual_seed(seed)
    spec = _spec(problem, cfg)
    env = BatchedBeliefEnv(problem, cfg.n_envs, spec=spec, seed=seed)
    D, A = env.encoder.size, problem.model.num_actions
    actor_net = mlp(D, cfg.hidden, A)
    actor = ProbabilisticActor(
        TensorDictModule(actor_net, in_keys=["observation"], out_keys=["logits"]),
        in_keys={"logits": "logits", "mask": "action_mask"},
        out_keys=["action"],
        distribution_class=MaskedCategorical,
        return_log_prob=True,
    )
    critic = ValueOperator(mlp(D, cfg.hidden, 1), in_keys=["observation"])
    gae = GAE(gamma=problem.model.discount, lmbda=cfg.gae_lambda, value_network=critic, average_gae=True)
    loss = ClipPPOLoss(
        actor, critic, clip_epsilon=cfg.clip, entropy_coeff=cfg.entropy, critic_coeff=1.0, loss_critic_type="smooth_l1"
    )
    opt = torch.optim.Adam(loss.parameters(), lr=cfg.lr)
    collector = Collector(
        env,
        actor,
        frames_per_batch=cfg.frames_per_batch,
        total_frames=cfg.frames,
        auto_register_policy_transforms=False,
    )
    record, t0, frames = [], time.perf_counter(), 0
    for data in collector:
        frames += data.numel()
        record.append(float(data["next", "reward"].mean()))
        for _ in range(cfg.epochs):
            with torch.no_grad():
                gae(data)
            flat = data.reshape(-1)
            for idx in torch.randperm(flat.numel()).split(cfg.minibatch):
                out = loss(flat[idx])
                total = out["loss_objective"] + out["loss_critic"] + out["loss_entropy"]
                opt.zero_grad()
                total.backward()
                nn.utils.clip_grad_norm_(loss.parameters(), 1.0)
                opt.step()
        collector.update_policy_weights_()
        if log is not None and len(record) % 10 == 0:
            log(
                f"ppo {problem.name}: {frames} frames, mean reward/step {record[-1]:.3f}, "
                f"{time.perf_counter() - t0:.0f} s"
            )
    collector.shutdown()
    payload = {
        "kind": "ppo",
        "problem": problem.name,
        "features": asdict(spec),
        "hidden": list(cfg.hidden),
        "obs_dim": D,
        "num_actions": A,
        "actor": actor_net.state_dict(),
        "config": asdict(cfg),
        "train": {"frames": frames, "seconds": time.perf_counter() - t0, "seed": seed, "batch_return": record},
    }
    if path is not None:
        save_checkpoint(path, payload)
    return payload


class PPOPlanner:
    """The trained actor as a fixed policy: the most probable legal action (budget ignored).

    Args:
        problem: the problem the actor was trained on (its name must match the checkpoint's).
        payload: a checkpoint payload of :func:`train_ppo`.
    """

    def __init__(self, problem: Problem, payload: dict):
        if payload.get("kind") != "ppo":
            raise CheckpointError(f"not a PPO checkpoint (kind {payload.get('kind')!r})")
        if payload["problem"] != problem.name:
            raise CheckpointError(f"PPO checkpoint was trained on {payload['problem']!r}, not {problem.name!r}")
        self.problem, self.model = problem, problem.model
        self.encoder = FeatureEncoder(
            problem.model, problem.prior, FeatureSpec(**payload["features"]), initial_state=problem.initial_state
        )
        if self.encoder.size != payload["obs_dim"] or self.model.num_actions != payload["num_actions"]:
            raise CheckpointError(
                f"PPO checkpoint expects {payload['obs_dim']} features and "
                f"{payload['num_actions']} actions, the problem gives {self.encoder.size} and "
                f"{self.model.num_actions}"
            )
        self.net = mlp(payload["obs_dim"], tuple(payload["hidden"]), payload["num_actions"])
        self.net.load_state_dict(payload["actor"])
        self.net.eval()
        self._t = 0

    def plan(self, s, belief, budget=None, steps_left=None) -> PlanResult:
        t0 = time.perf_counter()
        togo = steps_left if steps_left is not None else self.problem.max_steps - self._t
        with torch.no_grad():
            logits = self.net(torch.as_tensor(self.encoder(s, belief, togo), dtype=torch.float32)).numpy()
        legal = list(self.model.actions(s))
        a = legal[int(np.argmax(logits[legal]))]
        A = self.model.num_actions
        return PlanResult(int(a), np.full(A, np.nan), np.zeros(A, dtype=np.int64), 0, time.perf_counter() - t0)

    def advance(self, a, o) -> None:
        self._t += 1

    def reset(self) -> None:
        self._t = 0


@budgetless
def ppo_policy(problem: Problem, seed: int, settings, checkpoint: str) -> PPOPlanner:
    """Planner factory (conf/planner/ppo_*.yaml): the PPO actor of ``checkpoint``."""
    return PPOPlanner(problem, load_checkpoint(checkpoint))


__all__ = ["PPOConfig", "PPOPlanner", "mlp", "ppo_policy", "train_ppo"]
