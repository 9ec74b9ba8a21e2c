"""SO-SAS: shared autonomy with stochastic operators as a MOMDP (seed Ch.4, Def. 2-6, eq. 1-5).

The structured definition is kept here -- operators, their performance profile states and
models, active and dormant operator models -- and :meth:`SOSAS.compile` turns it into a
:class:`hybridsa.models.pomdp.TabularPOMDP` whose observable state ``s`` is the environment
state (an int from a :class:`StateSpace`), whose hidden state ``x`` is the joint profile index
and whose observation is ``s'`` (eq. 4, the Dirac observation).  The compiled model is what the
one MCTS engine and :class:`hybridsa.beliefs.CategoricalBelief` use: POMCP on the SO-SAS is the
engine with the exact categorical belief.  Its search tree is keyed by ``(a, s')`` from the real
root state, so a node's history includes the observable states (seed section 5).

Shapes: ``S`` environment states, ``L_i`` profiles of operator i, ``X = prod L_i`` joint
profiles, ``A = N`` actions (action i hands control to operator i).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from hybridsa.beliefs.categorical import CategoricalBelief
from hybridsa.models.mdp import validate_stochastic
from hybridsa.models.pomdp import TabularPOMDP
from hybridsa.types import ModelError


class StateSpace:
    """A finite product of named factors, encoded as ints (row-major, last factor fastest).

    Args:
        factors: ordered mapping ``name -> sequence of values`` (e.g. ``{"node": [...], "GP1": [0, 1]}``).
    """

    def __init__(self, factors: dict[str, Sequence]):
        if not factors:
            raise ModelError("a StateSpace needs at least one factor")
        self.names = list(factors)
        self.values = [tuple(v) for v in factors.values()]
        for n, v in zip(self.names, self.values):
            if not v:
                raise ModelError(f"state factor {n!r} has no values")
        self.sizes = [len(v) for v in self.values]
        self.size = int(np.prod(self.sizes))
        self._index = [{val: i for i, val in enumerate(v)} for v in self.values]

    def __len__(self) -> int:
        return self.size

    def encode(self, state: Sequence) -> int:
        """Tuple of factor values -> int in ``[0, size)``."""
        if len(state) != len(self.names):
            raise ModelError(f"state {state!r} has {len(state)} factors, expected {self.names}")
        i = 0
        for k, (val, idx) in enumerate(zip(state, self._index)):
            if val not in idx:
                raise ModelError(f"{val!r} is not a value of state factor {self.names[k]!r}")
            i = i * self.sizes[k] + idx[val]
        return i

    def decode(self, i: int) -> tuple:
        """Int -> tuple of factor values."""
        if not 0 <= i < self.size:
            raise ModelError(f"state index {i} out of range [0, {self.size})")
        out = []
        for k in range(len(self.sizes) - 1, -1, -1):
            i, r = divmod(i, self.sizes[k])
            out.append(self.values[k][r])
        return tuple(reversed(out))

    def label(self, i: int) -> str:
        """A readable name for messages, e.g. ``(node=W1, GP1=0)``."""
        return "(" + ", ".join(f"{n}={v}" for n, v in zip(self.names, self.decode(i))) + ")"

    def __iter__(self):
        return itertools.product(*self.values)


@dataclass
class Operator:
    """One operator of the SA system (seed Def. 2-5).

    Attributes:
        name: e.g. "human".
        profiles: names of the performance profile states X^i (Def. 2), length L.
        profile_models: array (L, S, S): T_j^i(s, s') of the performance profile models (Def. 3).
        active: array (L, L) or (S, L, L): P(chi' | s, chi) while in control (eq. 1).
        dormant: array (L, L): T_dormant(chi, chi') while not in control (Def. 5).
        human: whether the operator is a human (only informs baselines and labels).
    """

    name: str
    profiles: Sequence[str]
    profile_models: np.ndarray
    active: np.ndarray | None = None
    dormant: np.ndarray | None = None
    human: bool = False

    def __post_init__(self):
        self.profiles = tuple(self.profiles)
        L = len(self.profiles)
        self.profile_models = np.asarray(self.profile_models, dtype=float)
        # A single-profile operator has trivial profile dynamics; static profiles are identity.
        self.active = np.eye(L) if self.active is None else np.asarray(self.active, dtype=float)
        self.dormant = np.eye(L) if self.dormant is None else np.asarray(self.dormant, dtype=float)

    @property
    def num_profiles(self) -> int:
        return len(self.profiles)


def _check_rows(P: np.ndarray, where) -> None:
    """Raise ModelError naming ``where(index)`` for the first row of P (last axis) that is not a distribution."""
    validate_stochastic(P, "", where=where)


class SOSAS:
    """The SO-SAS MOMDP (seed Def. 6) built from any number of operators.

    Args:
        space: the environment state space S^E (S states).
        operators: the N operators; action i selects operator i.
        reward: array (S, S): R^E(s, s') over environment transitions.
        initial_state: s_0^E, a tuple of factor values or an int.
        prior: array (X,) over joint profiles, or a sequence of per-operator arrays (L_i,) whose
            product is taken (independent operators).
        discount: gamma in (0, 1].
        terminal: optional boolean mask (S,) of absorbing states (zero reward, nothing changes).
        info: free-form metadata carried onto the compiled model (e.g. the fatigue parameter).

    Raises:
        ModelError: naming the operator, profile and state of a malformed profile model, or the
            operator (and state) of malformed profile dynamics.
    """

    def __init__(
        self,
        space: StateSpace,
        operators: Sequence[Operator],
        reward,
        initial_state,
        prior,
        discount: float = 1.0,
        terminal=None,
        info: dict | None = None,
    ):
        self.space, self.operators = space, list(operators)
        if not self.operators:
            raise ModelError("a SO-SAS needs at least one operator")
        S = space.size
        self.reward = np.asarray(reward, dtype=float)
        if self.reward.shape != (S, S):
            raise ModelError(f"reward R^E must have shape (S, S)=({S}, {S}), got {self.reward.shape}")
        for op in self.operators:
            self._validate(op, S)
        self.num_profiles = [op.num_profiles for op in self.operators]
        self.num_hidden = int(np.prod(self.num_profiles))
        self.initial_state = (
            initial_state if isinstance(initial_state, (int, np.integer)) else space.encode(initial_state)
        )
        self.prior = self._joint_prior(prior)
        self.discount = float(discount)
        self.terminal = np.zeros(S, dtype=bool) if terminal is None else np.asarray(terminal, dtype=bool)
        if self.terminal.shape != (S,):
            raise ModelError(f"terminal mask must have shape ({S},), got {self.terminal.shape}")
        self.info = dict(info or {})

    # ----- validation -----
    def _validate(self, op: Operator, S: int) -> None:
        L = op.num_profiles
        if L < 1:
            raise ModelError(f"operator {op.name!r} has no performance profile states")
        if op.profile_models.shape != (L, S, S):
            raise ModelError(
                f"operator {op.name!r}: profile_models must have shape (L, S, S)=({L}, {S}, {S}), "
                f"got {op.profile_models.shape}"
            )
        _check_rows(
            op.profile_models,
            lambda i: f"operator {op.name!r}, profile {op.profiles[i[0]]!r}, state {self.space.label(i[1])}",
        )
        if op.active.shape not in ((L, L), (S, L, L)):
            raise ModelError(
                f"operator {op.name!r}: active profile dynamics must be (L, L) or (S, L, L), got {op.active.shape}"
            )
        act = np.broadcast_to(op.active, (S, L, L))
        _check_rows(
            act,
            lambda i: (
                f"operator {op.name!r}, active model, state {self.space.label(i[0])}, profile {op.profiles[i[1]]!r}"
            ),
        )
        op.active = np.ascontiguousarray(act)
        if op.dormant.shape != (L, L):
            raise ModelError(f"operator {op.name!r}: dormant model must be (L, L)=({L}, {L}), got {op.dormant.shape}")
        _check_rows(op.dormant, lambda i: f"operator {op.name!r}, dormant model, profile {op.profiles[i[0]]!r}")

    def _joint_prior(self, prior) -> np.ndarray:
        # A list of 1-D arrays is one prior per operator (independent); anything else is the joint prior.
        if isinstance(prior, (list, tuple)) and all(np.ndim(p) == 1 for p in prior):
            if len(prior) != len(self.operators):
                raise ModelError(f"got {len(prior)} per-operator priors for {len(self.operators)} operators")
            p = np.ones(1)
            for op, pi in zip(self.operators, prior):
                pi = np.asarray(pi, dtype=float)
                if pi.shape != (op.num_profiles,):
                    raise ModelError(f"prior of operator {op.name!r} must have shape ({op.num_profiles},)")
                p = np.outer(p, pi).ravel()
        else:
            p = np.asarray(prior, dtype=float)
        if p.shape != (self.num_hidden,):
            raise ModelError(f"joint prior must have shape (X,)=({self.num_hidden},), got {p.shape}")
        _check_rows(p, lambda i: "prior over the joint profile states")
        return p

    # ----- joint profile encoding (mixed radix, operator 0 slowest) -----
    def joint(self, x: int) -> tuple[int, ...]:
        """Joint profile index -> per-operator profile indices."""
        return tuple(int(v) for v in np.unravel_index(x, self.num_profiles))

    def joint_index(self, profiles: Sequence[int]) -> int:
        """Per-operator profile indices -> joint profile index."""
        return int(np.ravel_multi_index(tuple(profiles), self.num_profiles))

    def hidden_names(self) -> list[str]:
        return [
            ",".join(op.profiles[j] for op, j in zip(self.operators, self.joint(x))) for x in range(self.num_hidden)
        ]

    # ----- eq. 1, 3, 5 -----
    def profile_transition(self) -> np.ndarray:
        """H[a, s, x, x'] = P_active^a(chi_a' | s, chi_a) * prod_{k != a} T_dormant^k(chi_k, chi_k'), shape (A, S, X, X)."""
        S, X, N = self.space.size, self.num_hidden, len(self.operators)
        H = np.ones((N, S, X, X))
        joints = [self.joint(x) for x in range(X)]
        for a in range(N):
            for x, jx in enumerate(joints):
                for x2, jx2 in enumerate(joints):
                    p = self.operators[a].active[:, jx[a], jx2[a]].copy()  # (S,)
                    for k, op in enumerate(self.operators):
                        if k != a:
                            p *= op.dormant[jx[k], jx2[k]]
                    H[a, :, x, x2] = p
        return H

    def transition(self) -> np.ndarray:
        """T[s, x, a, s', x'] of eq. 3 (terminal states made absorbing), shape (S, X, A, S, X)."""
        S, X, N = self.space.size, self.num_hidden, len(self.operators)
        H = self.profile_transition()
        T = np.zeros((S, X, N, S, X))
        for x in range(X):
            jx = self.joint(x)
            for a, op in enumerate(self.operators):
                E = op.profile_models[jx[a]]  # (S, S'): eq. 1's T_j^i with j the active operator's profile
                T[:, x, a] = E[:, :, None] * H[a, :, x][:, None, :]
        for s in np.flatnonzero(self.terminal):
            T[s] = 0.0
            for x in range(X):
                T[s, x, :, s, x] = 1.0
        return T

    def reward_table(self, T: np.ndarray | None = None) -> np.ndarray:
        """R[s, x, a] = sum_{s', x'} T * R^E(s, s') (eq. 5), zero in terminal states, shape (S, X, A)."""
        T = self.transition() if T is None else T
        R = np.einsum("sxaty,st->sxa", T, self.reward)
        R[self.terminal] = 0.0
        return R

    def compile(self) -> CompiledSOSAS:
        """The tabular MOMDP (observation = s'), carrying this structure as ``.sosas``."""
        return CompiledSOSAS(self)


class CompiledSOSAS(TabularPOMDP):
    """A TabularPOMDP compiled from a :class:`SOSAS`; ``sosas``, ``space`` and ``info`` stay attached
    so that baselines (planners/mdp_baselines.py) can rebuild MDPs from the structured definition."""

    def __init__(self, sosas: SOSAS):
        T = sosas.transition()
        names = {
            "states": [sosas.space.label(i) for i in range(sosas.space.size)],
            "hidden": sosas.hidden_names(),
            "actions": [op.name for op in sosas.operators],
        }
        super().__init__(T, sosas.reward_table(T), None, sosas.discount, sosas.terminal, None, names)
        self.sosas, self.space, self.info = sosas, sosas.space, sosas.info

    def prior_belief(self) -> CategoricalBelief:
        """The SO-SAS's b_0 as an exact belief bound to this model."""
        return CategoricalBelief(self.sosas.prior, self)


@dataclass
class Recording:
    """Recorded games of one player in a known profile, as observed environment transitions.

    Attributes:
        transitions: list of ``(s, s')`` int pairs (every step of every game).
        games: number of games recorded.
    """

    transitions: list = field(default_factory=list)
    games: int = 0

    def counts(self, S: int) -> np.ndarray:
        """C[s, s'] transition counts, shape (S, S)."""
        C = np.zeros((S, S))
        for s, s2 in self.transitions:
            C[s, s2] += 1
        return C


def frequency_model(counts: np.ndarray, fallback: np.ndarray) -> np.ndarray:
    """A profile model by transition frequencies (seed section 5.2), with a fallback for unseen states.

    Args:
        counts: (S, S) transition counts.
        fallback: (S, S) rows used for states never visited in the data (must be stochastic).

    Returns:
        (S, S) stochastic matrix: counts normalised per row where the row has data, else fallback.
    """
    n = counts.sum(axis=1, keepdims=True)
    return np.where(n > 0, counts / np.maximum(n, 1), fallback)
