"""Multi-robot shared autonomy with one uncertain human (seed Ch.7 Defs. 4.1 and 4.2).

* :class:`RobotSA` is robot i's single-robot shared-autonomy model ``M_SA^i`` (Def. 4.1): one
  :class:`~hybridsa.models.hppmdp.HPPMDP` whose first ``num_auto`` actions are the robot's own
  (constant transition rows, eq. 3 second case) and whose next ``num_auto`` actions are the
  human's (polynomial rows in the human's θ, eq. 3 first case).  Human action ``num_auto + k`` is
  "the human does choice k" (teleoperates the same move, recovers from a fail state, ...), which
  lets the joint model encode "who gets the human" separately from "what each robot does".
  It also carries ``M_i``, the autonomy-only MDP, whose value-iteration value ``V_i(s)`` is the
  bidding horizon value (seed §5.2.1).
* :class:`JointSAModel` is the K-robot model ``M_SA`` (Def. 4.2, eq. 5): a product of the K
  robots with at most one human action per joint action and the joint reward the sum.  States are
  tuples of local states; the K robots share one θ.  It is generative (the MCTS engine: the joint
  HPP-MDP baseline) and explicit (``predictive`` / ``expected_reward`` / ``is_terminal``, so the
  exact solver runs on small instances).

Joint actions are integers: ``a = h * C + sum_i c_i * stride_i`` where ``h = 0`` means no human
and ``h = j + 1`` gives the human to robot j, ``c_i`` is robot i's choice (``0 .. num_auto_i - 1``)
and ``C = prod_i num_auto_i``.  A finished robot (terminal local state) takes choice 0 and is
not stepped; the human cannot be given to it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from functools import cached_property

import numpy as np

from hybridsa.beliefs.bernstein import BernsteinPoly
from hybridsa.beliefs.polynomial import PolynomialBelief
from hybridsa.models.hppmdp import HPPMDP
from hybridsa.models.mdp import TabularMDP
from hybridsa.types import FastRNG, ModelError, check_indices


class RobotSA:
    """Robot i's single-robot shared-autonomy HPP-MDP ``M_SA^i`` (seed Def. 4.1, eqs. 3-4).

    Args:
        num_states: |S_i|; states are ints, a state without rows is terminal (absorbing).
        num_auto: number of robot choices; actions ``0..num_auto-1`` are the robot's,
            ``num_auto..2*num_auto-1`` the human's (human action ``num_auto + k`` pairs with choice k).
        transitions: ``{(s, a): {s2: float | BernsteinPoly}}`` in the SA action numbering; rows of
            robot actions must not depend on θ (the robot's behaviour is known).
        rewards: ``{(s, a): r}`` (R_i for robot actions, R_{i,h} for human actions, eq. 4).
        outcome_rewards: ``{(s, a, s2): r}`` added when s2 follows (s, a).
        domain / dim / prior: the human's parameter space and prior (shared by all robots).
        name: a label for messages.
        autonomy_horizon: None: ``V_i`` by SSP value iteration on ``M_i``.  An int H: the robot
            alone can be stuck forever (a navigation fail state, value -inf), so ``V_i`` and the
            autonomy-only policy are those of H remaining steps (finite-horizon backward induction).

    Raises:
        ModelError: a robot row that depends on θ, an action outside ``0..2*num_auto-1``, or any
            HPPMDP validation error (rows not summing to 1, probabilities outside [0, 1]).
    """

    def __init__(
        self,
        num_states: int,
        num_auto: int,
        transitions: Mapping,
        rewards: Mapping,
        outcome_rewards: Mapping | None = None,
        domain: str = "box",
        dim: int = 1,
        prior=None,
        discount: float = 1.0,
        name: str = "robot",
        autonomy_horizon: int | None = None,
    ):
        self.name, self.num_auto = name, int(num_auto)
        self.autonomy_horizon = autonomy_horizon
        for (s, a), row in transitions.items():
            if not 0 <= a < 2 * self.num_auto:
                raise ModelError(f"{name}: action {a} in state {s} is outside 0..{2 * self.num_auto - 1}")
            if a < self.num_auto:
                for s2, p in row.items():
                    if isinstance(p, BernsteinPoly) and np.ptp(p.coeffs) > 1e-12:
                        raise ModelError(
                            f"{name}: robot action {a} in state {s} -> {s2} depends on θ; "
                            f"only human actions (>= {self.num_auto}) may"
                        )
        self.model = HPPMDP(
            num_states,
            2 * self.num_auto,
            transitions,
            dict(rewards),
            outcome_rewards,
            domain=domain,
            dim=dim,
            discount=discount,
            prior=prior,
        )
        self.num_states, self.domain, self.dim = int(num_states), domain, int(dim)
        self._human = [
            frozenset(a for a in self.model.actions(s) if a >= self.num_auto) for s in range(self.num_states)
        ]
        self._auto = [tuple(a for a in self.model.actions(s) if a < self.num_auto) for s in range(self.num_states)]
        for s in range(self.num_states):
            if not self.model.is_terminal(s) and not self._auto[s]:
                raise ModelError(f"{name}: state {s} has no robot action (the robot must be able to act alone)")

    def is_human(self, a: int) -> bool:
        return a >= self.num_auto

    def auto_actions(self, s: int) -> tuple[int, ...]:
        """Legal robot actions in ``s`` (empty when terminal)."""
        return () if self.model.is_terminal(s) else self._auto[s]

    def human_actions(self, s: int) -> tuple[int, ...]:
        """Legal human actions in ``s`` (empty when terminal)."""
        return () if self.model.is_terminal(s) else tuple(sorted(self._human[s]))

    @cached_property
    def stuck_states(self) -> frozenset[int]:
        """Non-terminal states the robot alone can never leave (every robot row a self-loop)."""
        out = set()
        for s in range(self.num_states):
            if self.model.is_terminal(s):
                continue
            if all(set(self.model.rows[(s, a)]) == {s} for a in self._auto[s]):
                out.add(s)
        return frozenset(out)

    @cached_property
    def autonomy_mdp(self) -> TabularMDP:
        """``M_i``: the robot alone (human actions removed), a TabularMDP with (S, A_SA) arrays.

        In a state the robot alone can never leave (a navigation fail state: "only a human can
        leave it") the autonomy-only value would be -inf; there the human's actions are kept, at
        the prior-mean θ, so ``V_i`` is "the robot acts alone and the human only rescues it".
        """
        mean = (
            PolynomialBelief(self.domain, self.dim, density=self.model.prior_density).mean()
            if self.stuck_states
            else None
        )
        return self.autonomy_mdp_at(mean)

    def autonomy_mdp_at(self, rescue_theta) -> TabularMDP:
        """``M_i`` with the human's rescues in stuck states at ``rescue_theta`` (shape (dim,)).

        :attr:`autonomy_mdp` is this at the prior mean; the bidding system's ``rescue_value:
        posterior`` uses the current posterior mean, so a stuck robot values the rescue it will
        actually get from this human.
        """
        S, A = self.num_states, self.model.num_actions
        T, R = np.zeros((S, A, S)), np.zeros((S, A))
        legal = np.zeros((S, A), dtype=bool)
        stuck = self.stuck_states
        theta = None if rescue_theta is None else [float(v) for v in rescue_theta]
        for s in range(S):
            if self.model.is_terminal(s):
                T[s, :, s] = 1.0
                continue
            for a in range(A):
                if a in self._auto[s] or (s in stuck and a in self._human[s]):
                    probs = self.model.outcome_probs(s, a, theta if a >= self.num_auto else [0.5] * self.dim)
                    legal[s, a] = True
                    for s2, p in probs.items():
                        T[s, a, s2] = p
                        R[s, a] += p * self.model.outcome_rewards.get((s, a, s2), 0.0)
                    R[s, a] += self.model.R[s, a]
                else:
                    T[s, a, s] = 1.0
        return TabularMDP(T, R, discount=self.model.discount, terminal=self.model.terminal, legal=legal)

    def known_human_mdp(self, theta) -> TabularMDP:
        """``M_SA^i`` with the human's θ taken as known (Dahiya et al.'s assumption): (S, A) arrays."""
        S, A = self.num_states, self.model.num_actions
        T, R = np.zeros((S, A, S)), np.zeros((S, A))
        legal = np.zeros((S, A), dtype=bool)
        for s in range(S):
            if self.model.is_terminal(s):
                T[s, :, s] = 1.0
                continue
            for a in range(A):
                if a in self.model.actions(s) and (s, a) in self.model.rows:
                    legal[s, a] = True
                    for s2, p in self.model.outcome_probs(s, a, theta).items():
                        p = min(max(p, 0.0), 1.0)
                        T[s, a, s2] = p
                        R[s, a] += p * self.model.outcome_rewards.get((s, a, s2), 0.0)
                    R[s, a] += self.model.R[s, a]
                    T[s, a] /= T[s, a].sum()
                else:
                    T[s, a, s] = 1.0
        return TabularMDP(T, R, discount=self.model.discount, terminal=self.model.terminal, legal=legal)


class JointActions(Sequence):
    """The legal joint actions of one joint state, without materialising huge lists.

    ``in`` is a constant-time decode-and-check; iteration and indexing enumerate lazily.
    """

    def __init__(self, model: JointSAModel, s: tuple):
        self.model, self.s = model, s
        m = model
        self._choices = [tuple(sorted(m.robots[i].auto_actions(si))) or (0,) for i, si in enumerate(s)]
        self._humans = [j for j, sj in enumerate(s) if m.robots[j].human_actions(sj)]
        self._n_auto = int(np.prod([len(c) for c in self._choices]))
        self._len = None

    def _with_human(self, j: int) -> list:
        r, sj = self.model.robots[j], self.s[j]
        return [a - r.num_auto for a in r.human_actions(sj)]

    def __iter__(self):
        m = self.model
        for h in [None] + self._humans:
            lists = list(self._choices)
            if h is not None:
                lists[h] = self._with_human(h)
            for combo in _product(lists):
                yield m.encode(h, combo)

    def __len__(self):
        if self._len is None:
            total = self._n_auto
            for j in self._humans:
                total += self._n_auto // len(self._choices[j]) * len(self._with_human(j))
            self._len = total
        return self._len

    def __getitem__(self, i):
        if isinstance(i, slice):
            return list(self)[i]
        if i < 0:
            i += len(self)
        for k, a in enumerate(self):
            if k == i:
                return a
        raise IndexError(i)

    def __contains__(self, a) -> bool:
        return self.model.is_legal(self.s, a)


def _product(lists):
    if not lists:
        yield ()
        return
    head, *rest = lists
    for x in head:
        for tail in _product(rest):
            yield (x,) + tail


class JointSAModel:
    """The K-robot shared-autonomy HPP-MDP ``M_SA`` (seed Def. 4.2, eq. 5).

    Args:
        robots: the K single-robot models (same θ domain and dim).
        prior: prior density of the shared θ (None: uniform).
        discount: None uses the robots' (they must agree).

    Attributes:
        num_actions: ``(K + 1) * prod_i num_auto_i`` (see the module docstring for the encoding).
    """

    def __init__(self, robots: Sequence[RobotSA], prior=None, discount: float | None = None):
        if not robots:
            raise ModelError("a joint model needs at least one robot")
        self.robots = list(robots)
        r0 = self.robots[0]
        for r in self.robots[1:]:
            if (r.domain, r.dim) != (r0.domain, r0.dim):
                raise ModelError(f"{r.name}: θ lives on {r.domain}/{r.dim}, {r0.name}'s on {r0.domain}/{r0.dim}")
        gammas = {r.model.discount for r in self.robots}
        if discount is None and len(gammas) > 1:
            raise ModelError(f"robots disagree on the discount: {sorted(gammas)}")
        self.discount = float(discount if discount is not None else gammas.pop())
        self.K, self.domain, self.dim, self.prior_density = len(self.robots), r0.domain, r0.dim, prior
        self.strides, c = [], 1
        for r in self.robots:
            self.strides.append(c)
            c *= r.num_auto
        self.num_choices = c
        self.num_actions = (self.K + 1) * c
        self._local_cache: dict[int, tuple[int, ...]] = {}
        self._acts_cache: dict = {}
        # Hot path: plain-list terminal flags and step functions (numpy scalar indexing is slow).
        self._term = [r.model.terminal.tolist() for r in self.robots]
        self._steps = [r.model.step for r in self.robots]
        self._num_auto = [r.num_auto for r in self.robots]

    # ----- action encoding -----
    def encode(self, human: int | None, choices: Sequence[int]) -> int:
        """Joint action index of "human to robot ``human`` (None: nobody), robot i does choice c_i"."""
        h = 0 if human is None else human + 1
        return h * self.num_choices + sum(c * st for c, st in zip(choices, self.strides))

    def decode(self, a: int) -> tuple[int | None, tuple[int, ...]]:
        """``(human robot or None, choices)`` of a joint action index."""
        h, rest = divmod(int(a), self.num_choices)
        choices = tuple((rest // st) % r.num_auto for st, r in zip(self.strides, self.robots))
        return (None if h == 0 else h - 1), choices

    def local_actions(self, a: int) -> tuple[int | None, tuple[int, ...]]:
        """``(human robot or None, per-robot SA actions)``: the human robot's is a human action."""
        h, ch = self.decode(a)
        return h, tuple(c + (r.num_auto if i == h else 0) for i, (c, r) in enumerate(zip(ch, self.robots)))

    def is_legal(self, s: tuple, a) -> bool:
        try:
            h, la = self.local_actions(int(a))
        except (TypeError, ValueError):
            return False
        if not 0 <= int(a) < self.num_actions:
            return False
        for i, (r, si, ai) in enumerate(zip(self.robots, s, la)):
            if r.model.is_terminal(si):
                if i == h or ai != 0:
                    return False
            elif ai not in (r.human_actions(si) if i == h else r.auto_actions(si)):
                return False
        return True

    # ----- generative model -----
    def actions(self, s: tuple) -> JointActions | tuple:
        acts = self._acts_cache.get(s)
        if acts is None:
            acts = JointActions(self, s)
            if len(acts) <= 4096:  # small sets (the joint baseline's) as a plain tuple: fastest
                acts = tuple(acts)
            if len(self._acts_cache) < 200_000:
                self._acts_cache[s] = acts
        return acts

    def is_terminal(self, s: tuple) -> bool:
        return all(r.model.is_terminal(si) for r, si in zip(self.robots, s))

    def step(self, s: tuple, theta, a: int, rng: FastRNG):
        """Eq. 5: every unfinished robot steps; robot ``a|_h`` with the human's row at θ."""
        la = self._local_cache.get(a)
        if la is None:  # decoding costs a quarter of a joint step: do it once per joint action
            # checked here, once per action: decode(-1) would name robot -2 as the human's
            check_indices("JointSAModel.step", (a, self.num_actions, "joint action a"))
            la = self._local_cache[a] = self.local_actions(a)[1]
        out, total, done = [], 0.0, True
        for i, si in enumerate(s):
            term = self._term[i]
            if term[si]:
                out.append(si)
                continue
            s2i, _, rw, d, _ = self._steps[i](si, theta, la[i], rng)
            out.append(s2i)
            total += rw
            done = done and d
        s2 = tuple(out)
        return s2, theta, total, done, s2

    def lower(self, max_bytes: int | None = None):
        """This model as arrays for the compiled search (family "joint"; hybridsa/models/joint_lowering.py).

        Joint states are enumerated as flat indices (the LoweredModel's ``state_encoder`` maps a
        tuple to its index); rows are products of the robots' local outcomes, θ-polynomial only
        for the robot given the human.

        Raises:
            ModelError: the arrays would exceed ``max_bytes`` (default
                ``joint_lowering.MAX_BYTES``, 512 MiB); the message names the sizes.  The planner
                factory then runs the Python engine and logs why.
        """
        import logging

        from hybridsa.models.joint_lowering import lower_joint

        try:
            return lower_joint(self, max_bytes)
        except ModelError as err:
            logging.getLogger(__name__).warning("%s", err)
            raise

    # ----- beliefs -----
    def likelihood(self, s: tuple, a: int, s2: tuple, o=None):
        """``T_SA(s, a, s2)(θ)`` (eq. 5): the human robot's polynomial times the others' constants."""
        h, la = self.local_actions(a)
        const, poly = 1.0, None
        for i, (r, si, ai, s2i) in enumerate(zip(self.robots, s, la, s2)):
            if r.model.is_terminal(si):
                if s2i != si:
                    return BernsteinPoly.constant(0.0, self.domain, self.dim)
                continue
            if i == h:
                poly = r.model.likelihood(si, ai, s2i)
            else:
                const *= r.model.outcome_probs(si, ai, [0.5] * self.dim).get(s2i, 0.0)
        if poly is None:
            return BernsteinPoly.constant(const, self.domain, self.dim)
        return poly * const if const != 1.0 else poly

    def exact_belief(self) -> PolynomialBelief:
        """The shared prior over the human's θ as a PolynomialBelief bound to this joint model."""
        return PolynomialBelief(self.domain, self.dim, density=self.prior_density, likelihood=self.likelihood)

    # ----- explicit model (exact solver) -----
    def predictive(self, s: tuple, a: int, belief) -> list[tuple[tuple, tuple, float]]:
        """``[(s2, s2, P_b(s2 | s, a))]``: the product over robots, the human's factor E_b[T_θ]."""
        h, la = self.local_actions(a)
        outcomes = [((), 1.0)]
        for i, (r, si, ai) in enumerate(zip(self.robots, s, la)):
            if r.model.is_terminal(si):
                local = [(si, 1.0)]
            elif i == h:
                local = [(s2, p) for s2, _, p in r.model.predictive(si, ai, belief)]
            else:
                local = [(s2, p) for s2, p in r.model.outcome_probs(si, ai, [0.5] * self.dim).items() if p > 0]
            outcomes = [(pre + (s2,), p * q) for pre, p in outcomes for s2, q in local]
        return [(s2, s2, p) for s2, p in outcomes if p > 1e-15]

    def expected_reward(self, s: tuple, a: int, belief) -> float:
        _, la = self.local_actions(a)
        return float(
            sum(
                r.model.expected_reward(si, ai, belief)
                for r, si, ai in zip(self.robots, s, la)
                if not r.model.is_terminal(si)
            )
        )


def joint_state(robots: Sequence[RobotSA], starts: Sequence[int]) -> tuple:
    """The joint start state ``(s̄_1, ..., s̄_K)``, checked against each robot's state space."""
    if len(starts) != len(robots):
        raise ModelError(f"{len(starts)} start states for {len(robots)} robots")
    for r, s in zip(robots, starts):
        if not 0 <= s < r.num_states:
            raise ModelError(f"{r.name}: start state {s} outside 0..{r.num_states - 1}")
    return tuple(int(s) for s in starts)
