"""Exact H-step values of the Ch.4 MDP baselines' policies in the true SO-SAS world (no simulation).

Forward dynamic programming over an augmented state: Feng et al.'s deterministic-human policy over
(s, profile, human-task count), the stochastic-human one over (s, true profile, sampled profile). Used by
benchmarks/chapters/ch4_optimality_bound.py (the bound V*_H - V_det_H) and benchmarks/chapters/ch4_fig2_gap.py.
"""

from __future__ import annotations

import numpy as np

from hybridsa.planners.baselines.mdp_baselines import DeterministicHumanPolicy, StochasticHumanPolicy


def chain_value(start, horizon: int, transitions, terminal) -> tuple[float, float]:
    """H-step value of a fixed policy by forward dynamic programming over an augmented state.

    Args:
        start: the augmented start state (its first entry is the environment state s).
        transitions: ``f(state) -> (reward, [(next_state, probability), ...])`` under the policy.
        terminal: (S,) bool, absorbing environment states (no reward, not "unfinished").

    Returns:
        ``(value, unfinished)``: expected H-step return and P(mission not done after H steps).
    """
    dist = {start: 1.0}
    value = 0.0
    for _ in range(horizon):
        nxt: dict = {}
        for state, p in dist.items():
            if terminal[state[0]]:
                continue
            r, outs = transitions(state)
            value += p * r
            for key, q in outs:
                nxt[key] = nxt.get(key, 0.0) + p * q
        dist = nxt
    return value, sum(p for state, p in dist.items() if not terminal[state[0]])


def deterministic_value(model, s0: int, x0: int, horizon: int) -> tuple[float, float]:
    """H-step ``(value, unfinished)`` of Feng's deterministic-human policy in the true world ``model``."""
    pol = DeterministicHumanPolicy(model)
    n, human, T, R = pol.n, pol.human, model.T, model.R

    def step(state):  # state: (s, x, human tasks so far)
        s, x, c = state
        a = int(pol.policy[s, min(c, n)])
        c2 = c + (a == human)
        return R[s, x, a], [((int(s2), int(x2), c2), T[s, x, a, s2, x2]) for s2, x2 in zip(*np.nonzero(T[s, x, a]))]

    return chain_value((s0, x0, 0), horizon, step, model.terminal)


def stochastic_value(model, s0: int, x0: int, horizon: int) -> tuple[float, float]:
    """H-step ``(value, unfinished)`` of the stochastic-human MDP policy (profile sampled from eq. 2)."""
    pol = StochasticHumanPolicy(model)
    T, R, dyn = model.T, model.R, pol.profile_dyn

    def step(state):  # state: (s, true x, the policy's sampled x)
        s, x, y = state
        a = int(pol.policy[s, y])
        return R[s, x, a], [
            ((int(s2), int(x2), int(y2)), T[s, x, a, s2, x2] * dyn[s, y, a, y2])
            for s2, x2 in zip(*np.nonzero(T[s, x, a]))
            for y2 in np.flatnonzero(dyn[s, y, a])
        ]

    return chain_value((s0, x0, pol.start), horizon, step, model.terminal)
