"""``n`` copies of :class:`BeliefEnv` as one torchrl env with ``batch_size [n]``.

torchrl's per-step overhead (~60 us idle, a few ms on a loaded machine: /work/shared/LIBRARIES.md)
is paid once per batch instead of once per copy, which is what makes PPO on these domains
run in minutes on a CPU.  Each copy has its own world streams (seed ``seed + i``), hidden
state, belief and step count; ``_reset`` honours torchrl's partial-reset mask ``"_reset"``
(shape ``(n, 1)``), so a collector restarts only the copies that ended.

Spec per copy as :class:`BeliefEnv`: ``observation`` float32 (D,), ``action_mask`` bool (A,),
``action`` Categorical(A), ``reward`` float32 (1,), ``done``/``terminated``/``truncated`` (1,).
"""

from __future__ import annotations

import numpy as np
import torch
from tensordict import TensorDict
from torchrl.data import Bounded, Categorical, Composite, Unbounded
from torchrl.envs import EnvBase

from hybridsa.learn.features import FeatureEncoder, FeatureSpec
from hybridsa.types import Problem, check_index, make_rngs


class BatchedBeliefEnv(EnvBase):
    """``n`` independent episodes of one Problem (see the module docstring).

    Args:
        problem: the episode definition.
        n: number of copies (the batch size).
        spec: feature settings.
        seed: copy i uses world seed ``seed + i``.
    """

    def __init__(self, problem: Problem, n: int, spec: FeatureSpec | None = None, seed: int = 0, device="cpu"):
        if n < 1:
            raise ValueError(f"BatchedBeliefEnv needs n >= 1 copies, got {n}")
        super().__init__(device=device, batch_size=torch.Size([n]))
        self.problem, self.model, self.n = problem, problem.model, n
        self.encoder = FeatureEncoder(problem.model, problem.prior, spec, initial_state=problem.initial_state)
        A, D = self.model.num_actions, self.encoder.size
        B = torch.Size([n])
        self.observation_spec = Composite(
            observation=Unbounded(shape=(n, D), dtype=torch.float32, device=device),
            action_mask=Bounded(low=0, high=1, shape=(n, A), dtype=torch.bool, device=device),
            shape=B,
        )
        self.action_spec = Categorical(n=A, shape=B, dtype=torch.int64, device=device)
        self.reward_spec = Unbounded(shape=(n, 1), dtype=torch.float32, device=device)
        flag = lambda: Categorical(n=2, shape=(n, 1), dtype=torch.bool, device=device)
        self.full_done_spec = Composite(done=flag(), terminated=flag(), truncated=flag(), shape=B)
        self._masks = {}
        self._set_seed(seed)
        self._s, self._x, self._b, self._t = [None] * n, [None] * n, [None] * n, [0] * n

    def _mask(self, s) -> np.ndarray:
        m = self._masks.get(s)
        if m is None:
            m = np.zeros(self.model.num_actions, dtype=bool)
            m[list(self.model.actions(s))] = True
            self._masks[s] = m
        return m

    def _restart(self, i: int) -> None:
        self._s[i], self._b[i], self._t[i] = self.problem.initial_state, self.problem.prior, 0
        self._x[i] = self.problem.sample_hidden(self._np[i])

    def _observe(self) -> tuple[torch.Tensor, torch.Tensor]:
        T = self.problem.max_steps
        obs = np.stack([self.encoder(self._s[i], self._b[i], T - self._t[i]) for i in range(self.n)])
        mask = np.stack([self._mask(self._s[i]) for i in range(self.n)])
        return torch.as_tensor(obs, dtype=torch.float32), torch.as_tensor(mask)

    def _flags(self, done, term, trunc) -> dict:
        t = lambda v: torch.as_tensor(np.asarray(v, dtype=bool).reshape(self.n, 1))
        return {"done": t(done), "terminated": t(term), "truncated": t(trunc)}

    def _reset(self, tensordict=None, **kwargs) -> TensorDict:
        which = range(self.n)
        if tensordict is not None and "_reset" in tensordict:
            which = np.flatnonzero(tensordict["_reset"].reshape(self.n).numpy())
        for i in which:
            self._restart(int(i))
        obs, mask = self._observe()
        z = np.zeros(self.n, dtype=bool)
        return TensorDict(
            {"observation": obs, "action_mask": mask, **self._flags(z, z, z)},
            batch_size=self.batch_size,
            device=self.device,
        )

    def _step(self, tensordict: TensorDict) -> TensorDict:
        A = self.model.num_actions
        # every copy's action checked before any copy steps: a bad batch moves no world
        actions = [
            check_index(int(a), A, f"action of copy {i}", "BatchedBeliefEnv.step")
            for i, a in enumerate(tensordict["action"].reshape(self.n).tolist())
        ]
        rew, term, trunc = np.zeros(self.n, dtype=np.float32), np.zeros(self.n, bool), np.zeros(self.n, bool)
        for i, a in enumerate(actions):
            s = self._s[i]
            s2, x2, r, done, o = self.problem.env.step(s, self._x[i], a, self._rng[i])
            self._b[i] = self._b[i].update(s, a, s2, o)
            self._s[i], self._x[i], self._t[i] = s2, x2, self._t[i] + 1
            rew[i], term[i] = r, done
            trunc[i] = (not done) and self._t[i] >= self.problem.max_steps
        obs, mask = self._observe()
        return TensorDict(
            {
                "observation": obs,
                "action_mask": mask,
                "reward": torch.as_tensor(rew).reshape(self.n, 1),
                **self._flags(term | trunc, term, trunc),
            },
            batch_size=self.batch_size,
            device=self.device,
        )

    def _set_seed(self, seed: int | None):
        base = 0 if seed is None else int(seed)
        streams = [make_rngs(base + i) for i in range(self.n)]
        self._np, self._rng = [p for p, _ in streams], [q for _, q in streams]
        return seed


__all__ = ["BatchedBeliefEnv"]
