"""Any :class:`~hybridsa.types.Problem` as a torchrl ``EnvBase`` over belief features.

The agent sees what a planner sees: the observable state and the exact belief, encoded by the
learned layer's :class:`~hybridsa.learn.features.FeatureEncoder` (``[state, belief, steps to go]``).
The environment keeps the true hidden state, steps the problem's true world (``problem.env``),
updates the belief with the real ``(s, a, s', o)`` and pays the domain's reward.

Spec (torchrl 0.15 names, see /work/shared/LIBRARIES.md):
* ``observation``: float32 (D,), D = ``encoder.size``;
* ``action_mask``: bool (A,), the legal actions of the current state (for torchrl's ActionMask);
* ``action``: Categorical(A) (an integer); an illegal action is taken as the model defines it
  (RockSample: a no-op with reward 0), but one outside ``0..A-1`` raises
  :class:`~hybridsa.types.IndexRangeError` before the world or the belief moves;
* ``reward``: float32 (1,); ``terminated`` when the domain says ``done``, ``truncated`` at
  ``problem.max_steps``.

One ``step`` costs ~60 us of torchrl overhead (LIBRARIES.md), so planners keep calling the plain
Python model; this wrapper is for RL baselines and interop.
"""

from __future__ import annotations

import torch
from tensordict import TensorDict
from torchrl.data import Bounded, Categorical, Composite, Unbounded
from torchrl.envs import EnvBase

from hybridsa.learn.features import FeatureEncoder, FeatureSpec
from hybridsa.types import Problem, check_index, make_rngs


class BeliefEnv(EnvBase):
    """A torchrl environment of one Problem (see the module docstring).

    Args:
        problem: the episode definition (model, prior, start, true world, cut-off).
        spec: feature settings (default :class:`FeatureSpec`).
        seed: seed of the world's random streams (hidden start and dynamics).
    """

    def __init__(self, problem: Problem, spec: FeatureSpec | None = None, seed: int = 0, device="cpu"):
        super().__init__(device=device, batch_size=torch.Size([]))
        self.problem, self.model = problem, problem.model
        self.encoder = FeatureEncoder(problem.model, problem.prior, spec, initial_state=problem.initial_state)
        A, D = self.model.num_actions, self.encoder.size
        self.observation_spec = Composite(
            observation=Unbounded(shape=(D,), dtype=torch.float32, device=device),
            action_mask=Bounded(low=0, high=1, shape=(A,), dtype=torch.bool, device=device),
            shape=torch.Size([]),
        )
        self.action_spec = Categorical(n=A, shape=torch.Size([]), dtype=torch.int64, device=device)
        self.reward_spec = Unbounded(shape=(1,), dtype=torch.float32, device=device)
        flag = lambda: Categorical(n=2, shape=(1,), dtype=torch.bool, device=device)
        self.full_done_spec = Composite(done=flag(), terminated=flag(), truncated=flag(), shape=torch.Size([]))
        self._set_seed(seed)
        self._s = self._x = self._belief = None
        self._t = 0

    def _mask(self, s) -> torch.Tensor:
        m = torch.zeros(self.model.num_actions, dtype=torch.bool, device=self.device)
        m[list(self.model.actions(s))] = True
        return m

    def _obs(self) -> torch.Tensor:
        togo = self.problem.max_steps - self._t
        return torch.as_tensor(self.encoder(self._s, self._belief, togo), dtype=torch.float32, device=self.device)

    def _reset(self, tensordict=None, **kwargs) -> TensorDict:
        self._s, self._belief, self._t = self.problem.initial_state, self.problem.prior, 0
        self._x = self.problem.sample_hidden(self._np_rng)
        return TensorDict(
            {
                "observation": self._obs(),
                "action_mask": self._mask(self._s),
                "done": torch.zeros(1, dtype=torch.bool, device=self.device),
                "terminated": torch.zeros(1, dtype=torch.bool, device=self.device),
                "truncated": torch.zeros(1, dtype=torch.bool, device=self.device),
            },
            batch_size=torch.Size([]),
            device=self.device,
        )

    def _step(self, tensordict: TensorDict) -> TensorDict:
        # checked here: a model's step may not check (or may wrap a negative index), and the
        # belief must not move on an action the world did not take
        a = check_index(int(tensordict["action"]), self.model.num_actions, "action", "BeliefEnv.step")
        s, x = self._s, self._x
        s2, x2, r, done, o = self.problem.env.step(s, x, a, self._rng)
        self._belief = self._belief.update(s, a, s2, o)
        self._s, self._x, self._t = s2, x2, self._t + 1
        truncated = (not done) and self._t >= self.problem.max_steps
        flag = lambda v: torch.tensor([bool(v)], dtype=torch.bool, device=self.device)
        return TensorDict(
            {
                "observation": self._obs(),
                "action_mask": self._mask(s2),
                "reward": torch.tensor([float(r)], dtype=torch.float32, device=self.device),
                "done": flag(done or truncated),
                "terminated": flag(done),
                "truncated": flag(truncated),
            },
            batch_size=torch.Size([]),
            device=self.device,
        )

    def _set_seed(self, seed: int | None):
        self._np_rng, self._rng = make_rngs(0 if seed is None else int(seed))
        return seed

    @property
    def belief(self):
        """The current exact belief (read-only use)."""
        return self._belief

    @property
    def hidden(self):
        """The true hidden state (for tests and diagnostics)."""
        return self._x


__all__ = ["BeliefEnv"]
