"""The MDP baselines of seed Ch.4 section 5: Feng et al.'s deterministic-fatigue MDP, the
stochastic-human MDP, and the single mixed-human MDP of the skill game.

Each is solved exactly by value iteration (seed: "The MDPs ... are solved exactly using value
iteration") and wrapped as a :class:`hybridsa.planners.baselines.policies.Policy`.  None of them uses the
real belief the episode runner passes in: they each track their own idea of the human's profile
from the actions they chose, keep it in the policy object and clear it on ``reset()``
(:class:`PolicyPlanner` forwards ``reset``).  All take the compiled SO-SAS planning model
(:class:`hybridsa.models.momdp.CompiledSOSAS`) and rebuild their MDP from its structure.
"""

from __future__ import annotations

import numpy as np

from hybridsa.models.mdp import TabularMDP
from hybridsa.models.memo import per_model  # the runner builds a policy per episode: solve once per model
from hybridsa.models.momdp import CompiledSOSAS
from hybridsa.planners.solvers.value_iteration import value_iteration


def _single_profile_models(model: CompiledSOSAS, human: int) -> dict[int, np.ndarray]:
    """The (S, S) environment MC of every non-human operator, which must have one profile."""
    out = {}
    for a, op in enumerate(model.sosas.operators):
        if a == human:
            continue
        if op.num_profiles != 1:
            raise ValueError(
                f"these MDP baselines need single-profile non-human operators; {op.name!r} has {op.num_profiles}"
            )
        out[a] = op.profile_models[0]
    return out


def greedy(Q: np.ndarray, prefer: int, tol: float = 1e-9) -> np.ndarray:
    """Greedy actions of Q (..., A), ties within ``tol`` going to ``prefer``.

    In the UAV every task has the same cost structure, so "use the alert human now or later" are
    exact ties of the Bellman equation; float noise would otherwise pick at random.  Breaking them
    towards the human gives the seed's stated behaviour (human while alert, then autonomy).
    """
    best = Q.max(axis=-1)
    pol = Q.argmax(axis=-1)
    return np.where(Q[..., prefer] >= best - tol * np.maximum(1.0, np.abs(best)), prefer, pol)


def _terminal_rows(T: np.ndarray, terminal: np.ndarray) -> np.ndarray:
    """Make terminal rows self-loops for every action (the SO-SAS compile does the same)."""
    for s in np.flatnonzero(terminal):
        T[s] = 0.0
        T[s, :, s] = 1.0
    return T


def deterministic_human_mdp(
    model: CompiledSOSAS, n_f: float, human: int = 0, alert: int = 0, tired: int = 1
) -> TabularMDP:
    """Feng et al.'s MDP: the profile is observable and the human is tired after exactly n_f tasks.

    State ``(s, c)`` flattened as ``s * (n + 1) + c`` with ``c`` in 0..n the human tasks so far,
    ``n = round(n_f)`` (at least 1); the human is alert while ``c < n``.

    Returns:
        TabularMDP with S * (n + 1) states and the SO-SAS's actions.
    """
    sosas = model.sosas
    n = max(1, int(round(n_f)))
    S, C, A = sosas.space.size, n + 1, len(sosas.operators)
    others = _single_profile_models(model, human)
    hp = sosas.operators[human].profile_models
    T = np.zeros((S, C, A, S, C))
    for c in range(C):
        T[:, c, human, :, min(c + 1, n)] = hp[alert if c < n else tired]
        for a, E in others.items():
            T[:, c, a, :, c] = E
    T = T.reshape(S * C, A, S * C)
    term = np.repeat(sosas.terminal, C)
    T = _terminal_rows(T, term)
    R = np.einsum("iaj,ij->ia", T, np.kron(sosas.reward, np.ones((C, C))))
    R[term] = 0.0
    return TabularMDP(T, R, discount=sosas.discount, terminal=term)


def observable_profile_mdp(model: CompiledSOSAS) -> TabularMDP:
    """The SO-SAS with the joint profile treated as observable: states ``s * X + x``."""
    S, X, A = model.num_states, model.num_hidden, model.num_actions
    T = model.T.reshape(S * X, A, S * X)  # (s, x) flattened on both sides
    return TabularMDP(T, model.R.reshape(S * X, A), discount=model.discount, terminal=np.repeat(model.terminal, X))


def mixed_human_mdp(model: CompiledSOSAS, weights, visit_counts=None, human: int = 0) -> TabularMDP:
    """The single-profile MDP of section 5.2: the human's profile models pooled into one.

    Pooling ``p_m%`` of one player's data with ``(100 - p_m)%`` of the other's gives, per state,
    ``T_mix(s) ∝ sum_j w_j n_j(s) T_j(s)`` with ``n_j(s)`` the visits of profile j's data to s.

    Args:
        weights: (L,) mixing weights of the human's profiles (e.g. (1 - p_m, p_m)).
        visit_counts: (L, S) data visits per profile and state; None pools the models equally per state.

    Returns:
        TabularMDP over the environment states with the SO-SAS's actions.
    """
    sosas = model.sosas
    op = sosas.operators[human]
    w = np.asarray(weights, dtype=float)
    if w.shape != (op.num_profiles,) or np.any(w < 0) or not np.isclose(w.sum(), 1.0):
        raise ValueError(f"weights must be {op.num_profiles} non-negative numbers summing to 1, got {weights}")
    n = np.ones((op.num_profiles, sosas.space.size)) if visit_counts is None else np.asarray(visit_counts, float)
    mass = w[:, None] * n  # (L, S)
    tot = mass.sum(axis=0)
    # Where the weighted data never reach s, fall back to the plain weighted mixture of the models.
    mass = np.where(tot[None] > 0, mass / np.where(tot > 0, tot, 1)[None], w[:, None])
    Th = np.einsum("ls,lst->st", mass, op.profile_models)
    S, A = sosas.space.size, len(sosas.operators)
    T = np.zeros((S, A, S))
    T[:, human] = Th
    for a, E in _single_profile_models(model, human).items():
        T[:, a] = E
    T = _terminal_rows(T, sosas.terminal)
    R = np.einsum("sat,st->sa", T, sosas.reward)
    R[sosas.terminal] = 0.0
    return TabularMDP(T, R, discount=sosas.discount, terminal=sosas.terminal)


class DeterministicHumanPolicy:
    """Feng et al.'s policy: act optimally for "alert for exactly n_f^m tasks, then tired".

    Args:
        model: the compiled SO-SAS planning model (``info`` gives n_f and the indices).
        n_f: overrides ``model.info["n_f"]`` (the n_f^m of the seed).
    """

    def __init__(self, model: CompiledSOSAS, n_f: float | None = None):
        info = model.info
        self.human = info.get("human", 0)
        self.n = max(1, int(round(info["n_f"] if n_f is None else n_f)))
        alert, tired = info.get("alert", 0), info.get("tired", 1)
        self.policy = per_model(
            model,
            ("deterministic", self.n),
            lambda: greedy(
                value_iteration(deterministic_human_mdp(model, self.n, self.human, alert, tired)).Q, self.human
            ).reshape(model.num_states, self.n + 1),
        )
        self.reset()

    def reset(self) -> None:
        self.tasks = 0

    def act(self, s, belief=None, rng=None) -> int:
        a = int(self.policy[s, min(self.tasks, self.n)])
        if a == self.human:
            self.tasks += 1
        return a


class StochasticHumanPolicy:
    """The stochastic-human MDP policy: an optimal policy for the observable-profile MDP, fed a
    profile that is *sampled* from the profile dynamics after each action (eq. 2), ignoring the
    environment transitions (the seed's "samples this state from the model after each action").

    Args:
        model: the compiled SO-SAS planning model.
    """

    def __init__(self, model: CompiledSOSAS):
        self.model = model
        self.X = model.num_hidden
        self.policy = per_model(
            model,
            ("stochastic",),
            lambda: greedy(value_iteration(observable_profile_mdp(model)).Q, model.info.get("human", 0)).reshape(
                model.num_states, self.X
            ),
        )
        # P(x' | s, x, a) with s' marginalised out: the profile dynamics alone.
        self.profile_dyn = model.T.sum(axis=3)  # (S, X, A, X')
        self.start = int(np.argmax(model.sosas.prior))
        self.reset()

    def reset(self) -> None:
        self.x = self.start
        self._last = None

    def act(self, s, belief=None, rng: np.random.Generator | None = None) -> int:
        if self._last is not None:
            ps, pa = self._last
            rng = rng if rng is not None else np.random.default_rng()
            self.x = int(rng.choice(self.X, p=self.profile_dyn[ps, self.x, pa]))
        a = int(self.policy[s, self.x])
        self._last = (s, a)
        return a


class MixedHumanMDPPolicy:
    """Section 5.2's MDP policy: one human model pooled from the profiles' data with p_m.

    Args:
        model: the compiled skill-game SO-SAS; ``info["p_m"]`` (percent of high skill) and
            ``info["visit_counts"]`` ((L, S) data visits) are used unless given here.
        p_m: percent of games with the high-skill human in the model.
    """

    def __init__(self, model: CompiledSOSAS, p_m: float | None = None):
        info = model.info
        p = (info["p_m"] if p_m is None else p_m) / 100.0
        low, high = info.get("low", 0), info.get("high", 1)
        w = np.zeros(model.sosas.operators[info.get("human", 0)].num_profiles)
        w[low], w[high] = 1.0 - p, p
        self.policy = per_model(
            model,
            ("mixed", tuple(w)),
            lambda: greedy(
                value_iteration(mixed_human_mdp(model, w, info.get("visit_counts"), info.get("human", 0))).Q,
                info.get("human", 0),
            ),
        )

    def reset(self) -> None:
        pass

    def act(self, s, belief=None, rng=None) -> int:
        return int(self.policy[s])
