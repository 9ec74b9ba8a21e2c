"""A simulated stand-in for the seed's Angry Birds shared-autonomy study (Ch.4 section 5.2).

SIMULATED STAND-IN: the real game and the Datalabs agent cannot run here.  This module keeps the
study's structure -- one level with 5 birds and 6 pigs, played shot by shot, a human who is a
skilled player in p_d% of games and an unskilled one otherwise, an autonomous player, profile
models estimated from 150 recorded games per player by transition frequencies, reward = pigs
hit (+10 if all six) -- but the shot physics are the toy hit models below, defined here.

The level: six pigs behind ``SHIELDS = (0, 0, 1, 1, 2, 2)`` layers of blocks.  Players (the
hit probabilities depend on the target's shield, so they are state dependent):

==========  ===================================  ==================  ========  ===============
player      target                               P(hit | shield)     collapse  miss
==========  ===================================  ==================  ========  ===============
skilled     the least shielded pig               0.9 / 0.8 / 0.7     0.5       knocks one layer
unskilled   a random pig, ignoring obstacles     0.6 / 0.2 / 0.1     0         knocks one layer w.p. 0.3
auto        a random clear pig (shield 0); if    0.85 (clear);       0.1       knocks one layer
            none, a random pig                   0.3 / 0.15 blocked
==========  ===================================  ==================  ========  ===============

"collapse": after a hit, the structure falls on one more random pig with this probability (so a
six-pig sweep with five birds needs at least one collapse).  The real game state (the shields)
stays inside the simulator; the SO-SAS sees only (birds left, pigs left), and the game has ended
when either is zero (the seed's end flag is this derived condition).  The human's skill does not
change during a game: its active and dormant profile dynamics are the identity.
"""

from __future__ import annotations

import random
from functools import lru_cache

import numpy as np

from hybridsa.models.momdp import SOSAS, CompiledSOSAS, Operator, Recording, StateSpace, frequency_model
from hybridsa.types import Problem, check_index

BIRDS, PIGS, BONUS = 5, 6, 10.0
SHIELDS = (0, 0, 1, 1, 2, 2)
HUMAN, AUTO = 0, 1  # actions
LOW, HIGH = 0, 1  # human profile states
PLAYERS = ("unskilled", "skilled", "auto")  # human LOW, human HIGH, autonomy

HIT = {"skilled": (0.9, 0.8, 0.7), "unskilled": (0.6, 0.2, 0.1), "auto": (0.85, 0.3, 0.15)}
COLLAPSE = {"skilled": 0.5, "unskilled": 0.0, "auto": 0.1}
KNOCK = {"skilled": 1.0, "unskilled": 0.3, "auto": 1.0}


def shoot(player: str, shields: tuple, rng: random.Random) -> tuple:
    """One shot of ``player`` at the remaining pigs (their shields); returns the remaining shields."""
    pigs = list(shields)
    if player == "skilled":
        j = 0  # pigs are kept sorted by shield: the least protected pig
    elif player == "auto":
        clear = [i for i, sh in enumerate(pigs) if sh == 0]
        j = rng.choice(clear) if clear else rng.randrange(len(pigs))
    else:
        j = rng.randrange(len(pigs))
    if rng.random() < HIT[player][min(pigs[j], 2)]:
        pigs.pop(j)
        if pigs and rng.random() < COLLAPSE[player]:
            pigs.pop(rng.randrange(len(pigs)))
    elif pigs[j] > 0 and rng.random() < KNOCK[player]:
        pigs[j] -= 1
    return tuple(sorted(pigs))


def skill_space() -> StateSpace:
    """S^E = birds left (0..5) x pigs left (0..6)."""
    return StateSpace({"birds": tuple(range(BIRDS + 1)), "pigs": tuple(range(PIGS + 1))})


def game_reward(space: StateSpace) -> np.ndarray:
    """R^E(s, s') = pigs hit, +10 when the last pig falls, shape (S, S)."""
    pigs = np.array([space.decode(s)[1] for s in range(space.size)])
    hit = pigs[:, None] - pigs[None, :]
    return np.where(hit > 0, hit + BONUS * ((pigs[None, :] == 0) & (pigs[:, None] > 0)), 0.0).astype(float)


def play(players, rng: random.Random, space: StateSpace) -> list:
    """One game, shot i taken by ``players(i)``; returns the observed ``(s, s')`` transitions."""
    birds, shields, out = BIRDS, SHIELDS, []
    while birds > 0 and shields:
        s = space.encode((birds, len(shields)))
        shields = shoot(players(BIRDS - birds), shields, rng)
        birds -= 1
        out.append((s, space.encode((birds, len(shields)))))
    return out


def record(player: str, games: int, seed: int, space: StateSpace) -> Recording:
    """``games`` games played by ``player`` alone (the seed's 150 recorded games per player)."""
    rng = random.Random(seed)
    rec = Recording(games=games)
    for _ in range(games):
        rec.transitions.extend(play(lambda i: player, rng, space))
    return rec


def _fallback(space: StateSpace, C: np.ndarray) -> np.ndarray:
    """Rows for states the data never visit: the player's kill-count frequencies at the same number
    of pigs (any birds), else at any state, applied to the state; terminal states self-loop."""
    S = space.size
    F = np.zeros((S, S))
    dec = [space.decode(s) for s in range(S)]
    kills = {}
    for s in range(S):
        for s2 in np.flatnonzero(C[s]):
            k = dec[s][1] - dec[s2][1]
            kills.setdefault(dec[s][1], np.zeros(PIGS + 1))[k] += C[s, s2]
    overall = sum(kills.values()) if kills else np.eye(PIGS + 1)[0]
    for s, (b, p) in enumerate(dec):
        if b == 0 or p == 0:
            F[s, s] = 1.0
            continue
        k = kills.get(p, overall)[: p + 1]
        k = k / k.sum() if k.sum() > 0 else np.eye(p + 1)[0]
        for kk in np.flatnonzero(k):
            F[s, space.encode((b - 1, p - kk))] += k[kk]
    return F


@lru_cache(maxsize=8)
def estimated_models(games: int = 150, seed: int = 0):
    """Profile models and visit counts by transition frequency, one per player in ``PLAYERS``.

    Returns:
        ``(models (3, S, S), visits (3, S))``; cached, since every sweep point reuses the data.
    """
    space = skill_space()
    models, visits = [], []
    for k, player in enumerate(PLAYERS):
        C = record(player, games, seed * 1000 + k, space).counts(space.size)
        models.append(frequency_model(C, _fallback(space, C)))
        visits.append(C.sum(axis=1))
    return np.stack(models), np.stack(visits)


def make_skill_game(p_m: float = 50.0, games: int = 150, seed: int = 0) -> CompiledSOSAS:
    """The skill-game SO-SAS: human profiles (low, high) with b_0(high) = p_m%, one autonomy.

    (The seed's text writes b_0(low) = p_m% but defines p_m as the probability of high skill;
    we follow the definition.)

    Returns:
        CompiledSOSAS with S = 42, X = 2, A = 2 (human, auto), gamma = 1; ``info`` holds p_m and
        the data's per-profile visit counts for the mixed-human MDP baseline.
    """
    if not 0.0 <= p_m <= 100.0:
        raise ValueError(f"p_m is a percentage in [0, 100], got {p_m}")
    space = skill_space()
    models, visits = estimated_models(games, seed)
    human = Operator("human", ("low", "high"), models[:2], human=True)
    auto = Operator("auto", ("auto",), models[2:])
    terminal = np.array([b == 0 or p == 0 for b, p in space])
    info = {"p_m": float(p_m), "human": HUMAN, "auto": AUTO, "low": LOW, "high": HIGH, "visit_counts": visits[:2]}
    prior = [np.array([1.0 - p_m / 100.0, p_m / 100.0]), np.array([1.0])]
    return SOSAS(space, [human, auto], game_reward(space), (BIRDS, PIGS), prior, 1.0, terminal, info).compile()


class SkillGameWorld:
    """The simulator as the episode's true world: hidden ``x = (human player, shields)``.

    Observations are the observable ``(birds, pigs)`` index, as for the planning model.
    """

    num_actions, discount = 2, 1.0

    def __init__(self):
        self.space = skill_space()
        self.reward = game_reward(self.space)

    def actions(self, s):
        return (HUMAN, AUTO)

    def step(self, s, x, a, rng):
        if not 0 <= a < self.num_actions:  # any other action would silently shoot as the autonomous player
            check_index(a, self.num_actions, "action a", "SkillGame.step")
        player, shields = x
        birds, _ = self.space.decode(s)
        shields = shoot(player if a == HUMAN else "auto", shields, rng)
        s2 = self.space.encode((birds - 1, len(shields)))
        return s2, (player, shields), float(self.reward[s, s2]), birds - 1 == 0 or not shields, s2


def make_skill_game_problem(
    p_d: float = 50.0, p_m: float | str = "same", games: int = 150, seed: int = 0, world: str = "simulator"
) -> Problem:
    """A skill-game episode: the human is the skilled player with probability p_d%.

    Args:
        p_d: percent of games in which the human is the skilled player.
        p_m: the model's percent, or "same" (= p_d).
        world: "simulator" (the shot-level game; the model is then approximate, as in the seed)
            or "model" (the estimated SO-SAS itself).
    """
    pm = float(p_d) if p_m in ("same", None) else float(p_m)
    model = make_skill_game(pm, games, seed)
    if world == "simulator":
        env = SkillGameWorld()
        hidden = lambda rng: ("skilled" if rng.random() < p_d / 100.0 else "unskilled", SHIELDS)
    elif world == "model":
        env = model if pm == float(p_d) else make_skill_game(float(p_d), games, seed)
        hidden = lambda rng: HIGH if rng.random() < p_d / 100.0 else LOW
    else:
        raise ValueError(f"world must be 'simulator' or 'model', got {world!r}")
    return Problem(
        name="skill_game",
        model=model,
        prior=model.prior_belief(),
        initial_state=model.sosas.initial_state,
        sample_hidden=hidden,
        max_steps=BIRDS,
        timeout_is_failure=False,
        env=env,
        info={"p_d": float(p_d), "p_m": pm, "world": world, "games": games, "seed": seed},
    )
