"""The seed's Example 2 (Ch.5): a robot route under unknown weather, θ = (θ_D, θ_W, θ_F) on the 2-simplex.

Three MDPs describe the robot's motion in dry, wet and frozen weather; the true MDP is
``T = θ_D T^D + θ_W T^W + θ_F T^F`` (seed: "P^T_AB = P^D_AB θ_D + P^W_AB θ_W + P^F_AB θ_F"), a
simplex HP²-MDP (:func:`hybridsa.models.mixture.mixture_hppmdp`).

The seed's Figure 1 (the three MDPs) is not in the text, so the grid, terrain and numbers here
are our choices (documented, tested):

* a 5 × 5 grid, cell (x, y) -> state ``5 y + x``; start (0, 0), goal (4, 4); actions 0 north,
  1 east, 2 south, 3 west; every step costs 1; runs stop after ``max_steps`` (a failure).
* a 3 × 3 **lake** fills the middle (cells 1 <= x, y <= 3; moving into it stays), leaving two
  routes of 8 moves along the edges: a **dirt track** (row y = 0 for x >= 1, then column x = 4),
  east then north, and a **slope** (column x = 0 for y >= 1, then row y = 4), north then east.
  The start is the only **road** cell the robot can stand on.
* outcome of a move (a blocked move -- off the grid -- stays), by weather and terrain:

  ==========  ===========================  =================================  ===============================
  weather     road                         dirt                               slope
  ==========  ===========================  =================================  ===============================
  dry         move 0.95, stay 0.05         as road                            as road
  wet         move 0.8, stay 0.2           move 0.3, stay 0.7 (mud)           as road
  frozen      move 0.6, stay 0.2,          as road (frozen ground is firm)    move 0.3, slide back one cell
              overshoot 2 cells 0.2                                           0.5 (ice), stay 0.2
  ==========  ===========================  =================================  ===============================

So the dirt route is bad when it is wet and the slope route is bad when it is frozen; which is
shorter in expectation flips with θ_W vs θ_F.  Every move shows some of the weather (dry moves rarely stall; wet
ones stall, frozen road overshoots), and a route can be abandoned at the cost of walking back.
"""

from __future__ import annotations

import numpy as np

from hybridsa.models.mixture import dirichlet_hidden, mixture_hppmdp
from hybridsa.types import Problem

SIZE = 5
MOVES = ((0, 1), (1, 0), (0, -1), (-1, 0))
START, GOAL = (0, 0), (4, 4)
WEATHERS = ("dry", "wet", "frozen")


def terrain(x: int, y: int) -> str:
    """``'road'``, ``'dirt'`` or ``'slope'`` of cell (x, y) (see the module docstring)."""
    if (y == 0 and x >= 1) or (x == SIZE - 1 and y < SIZE - 1):
        return "dirt"
    if (x == 0 and y >= 1) or (y == SIZE - 1 and x < SIZE - 1):
        return "slope"
    return "road"


def _cell(x, y):
    return y * SIZE + x


def is_lake(x: int, y: int) -> bool:
    """The 3 × 3 lake in the middle: not enterable, so only the two edge routes remain."""
    return 1 <= x <= SIZE - 2 and 1 <= y <= SIZE - 2


def _go(x, y, dx, dy, k=1):
    nx, ny = x + k * dx, y + k * dy
    if 0 <= nx < SIZE and 0 <= ny < SIZE and not is_lake(nx, ny):
        return nx, ny
    if k == 2:  # an overshoot off the grid (or into the lake) stops one cell on
        return _go(x, y, dx, dy, 1)
    return x, y


def move_outcomes(weather: str, x: int, y: int, a: int) -> dict[tuple[int, int], float]:
    """``{cell: probability}`` of action ``a`` from (x, y) in one weather's MDP."""
    dx, dy = MOVES[a]
    t = terrain(x, y)
    one, stay = _go(x, y, dx, dy), (x, y)
    out: dict[tuple[int, int], float] = {}

    def add(c, p):
        out[c] = out.get(c, 0.0) + p

    if weather == "dry":
        add(one, 0.95), add(stay, 0.05)
    elif weather == "wet":
        p = 0.3 if t == "dirt" else 0.8
        add(one, p), add(stay, 1.0 - p)
    elif weather == "frozen":
        if t == "slope":
            add(one, 0.3), add(_go(x, y, -dx, -dy), 0.5), add(stay, 0.2)
        else:
            add(one, 0.6), add(stay, 0.2), add(_go(x, y, dx, dy, 2), 0.2)
    else:
        raise ValueError(f"weather must be one of {WEATHERS}, got {weather!r}")
    return out


def weather_mdps() -> list[np.ndarray]:
    """The three component tables T^D, T^W, T^F, each (25, 4, 25) (goal rows absorbing)."""
    S = SIZE * SIZE
    Ts = []
    for w in WEATHERS:
        T = np.zeros((S, 4, S))
        for y in range(SIZE):
            for x in range(SIZE):
                s = _cell(x, y)
                for a in range(4):
                    if (x, y) == GOAL:
                        T[s, a, s] = 1.0
                        continue
                    for c, p in move_outcomes(w, x, y, a).items():
                        T[s, a, _cell(*c)] += p
        Ts.append(T)
    return Ts


def make_weather_problem(max_steps: int = 60) -> Problem:
    """Example 2 as an episode: θ ~ Dirichlet(1, 1, 1) (uniform on the 2-simplex) per run.

    Returns:
        a Problem named ``weather``; the exact prior is the uniform simplex PolynomialBelief.
    """
    S = SIZE * SIZE
    terminal = np.zeros(S, bool)
    terminal[_cell(*GOAL)] = True
    model = mixture_hppmdp(weather_mdps(), -np.ones((S, 4)), terminal=terminal)
    model.info = {"start": START, "goal": GOAL, "components": list(WEATHERS)}
    return Problem(
        name="weather",
        model=model,
        prior=model.exact_belief(),
        initial_state=_cell(*START),
        sample_hidden=dirichlet_hidden(3),
        max_steps=max_steps,
        timeout_is_failure=True,
        info=dict(model.info),
    )
