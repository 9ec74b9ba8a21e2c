"""The seed's modified Grid5 (Ch.5, after Guez, Silver and Dayan 2012) as an HP²-MDP.

A 5×5 grid; cell ``(x, y)`` has column ``x`` (west -> east) and row ``y`` (south -> north) and
state id ``5 y + x``.  The agent starts at ``(0, 0)``; the goal ``(4, 4)`` ends the episode;
the reset square ``(3, 4)`` lies next to the goal, and entering it sends the agent back to the
start (the observed next state *is* the start).  Every step costs 1 (reward -1).  Actions:
0 north, 1 east, 2 south, 3 west.

Transitions (the seed's Fig. 2a is not in the text; this form follows its description: two
global latent parameters θ = (θ1, θ2), independent and uniform on [0, 1], and known local
parameters α_x per column and β_y per row).  From cell (x, y) the intended move is disturbed by
two independent slips, one governed by α_x θ1, the other by β_y θ2:

=================================  ============================
outcome                            probability
=================================  ============================
intended move                      (1 - α_x θ1) (1 - β_y θ2)
slip clockwise (90° right)         α_x θ1 (1 - β_y θ2)
slip counter-clockwise (90° left)  (1 - α_x θ1) β_y θ2
stay                               α_x θ1 β_y θ2
=================================  ============================

A move off the grid stays; outcomes landing on the same cell are summed.  The four products sum
to 1 identically and each lies in [0, 1] whenever α_x, β_y ∈ [0, 1] (the model validates this,
seed eq. 3).  Because every cell's probabilities depend on the same θ, what the agent sees in
one cell informs every other cell: the transitions are dependent, unlike Guez et al.'s
Dirichlet-per-(s, a) Grid5.

Worked example (defaults α = (0.1, 0.2, 0.3, 0.5, 0.8), β = (0.8, 0.5, 0.3, 0.2, 0.1)): at cell
(2, 1), α_2 = 0.3 and β_1 = 0.5; acting east gives

* (3, 1) east with ``(1 - 0.3 θ1)(1 - 0.5 θ2)``,
* (2, 0) south (clockwise of east) with ``0.3 θ1 (1 - 0.5 θ2)``,
* (2, 2) north (counter-clockwise) with ``(1 - 0.3 θ1) 0.5 θ2``,
* (2, 1) stay with ``0.15 θ1 θ2``.

At θ = (0.5, 0.5) these are 0.6375, 0.1125, 0.2125 and 0.0375.  In Bernstein form (degree (1, 1),
coefficients at the corners θ ∈ {0, 1}²) "east" is ``[[1, 0.5], [0.7, 0.35]]``.

The defaults make the route matter: the southern rows slip with θ2, the eastern columns with
θ1, and the two shortest routes (east along row 0 then north up column 4, or north up column 0
then east along row 3) meet the slips in different cells; from (3, 3) a counter-clockwise slip
while moving east lands on the reset square.  Which route is best depends on θ
(tests/domains/test_grid5.py checks this with value iteration at known θ).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from hybridsa.beliefs.bernstein import BernsteinPoly
from hybridsa.models.hppmdp import HPPMDP
from hybridsa.types import ModelError, Problem

SIZE = 5
NORTH, EAST, SOUTH, WEST = 0, 1, 2, 3
ACTION_NAMES = ("north", "east", "south", "west")
MOVES = ((0, 1), (1, 0), (0, -1), (-1, 0))  # (dx, dy) of N, E, S, W
START, GOAL, RESET = (0, 0), (4, 4), (3, 4)
DEFAULT_ALPHA = (0.1, 0.2, 0.3, 0.5, 0.8)
DEFAULT_BETA = (0.8, 0.5, 0.3, 0.2, 0.1)


def cell_id(x: int, y: int) -> int:
    """State id of cell (x, y)."""
    return y * SIZE + x


def cell_of(s: int) -> tuple[int, int]:
    """Cell (x, y) of state id ``s``."""
    return s % SIZE, s // SIZE


def _bilinear(a: float, b: float, slip1: bool, slip2: bool) -> BernsteinPoly:
    """One outcome product, e.g. ``a θ1 (1 - b θ2)`` for (slip1, slip2) = (True, False).

    The Bernstein coefficients of a product of linear factors are the products of the factors'
    end values, so ``c[i, j] = f1(i) f2(j)`` for i, j ∈ {0, 1}.
    """
    f1 = np.array([0.0, a]) if slip1 else np.array([1.0, 1.0 - a])
    f2 = np.array([0.0, b]) if slip2 else np.array([1.0, 1.0 - b])
    return BernsteinPoly(np.outer(f1, f2), "box", 2)


def outcome_cells(x: int, y: int, a: int) -> dict[str, tuple[int, int]]:
    """The cells of the four outcomes of action ``a`` in (x, y), before any reset."""

    def go(d):
        nx, ny = x + d[0], y + d[1]
        return (nx, ny) if 0 <= nx < SIZE and 0 <= ny < SIZE else (x, y)

    return {"intended": go(MOVES[a]), "cw": go(MOVES[(a + 1) % 4]), "ccw": go(MOVES[(a - 1) % 4]), "stay": (x, y)}


def make_grid5(
    alpha: Sequence[float] = DEFAULT_ALPHA, beta: Sequence[float] = DEFAULT_BETA, start=START, goal=GOAL, reset=RESET
) -> HPPMDP:
    """Build the Grid5 HP²-MDP.

    Args:
        alpha: α_x for the columns x = 0..4 (scales θ1), each in [0, 1].
        beta: β_y for the rows y = 0..4 (scales θ2), each in [0, 1].
        start, goal, reset: cells (x, y).

    Returns:
        an HPPMDP with S = 25, A = 4, dim 2 on the box, reward -1 per step, uniform prior,
        the goal terminal and the reset square never occupied (it maps to the start).

    Raises:
        ModelError: a local parameter outside [0, 1] (named), or overlapping special cells.
    """
    alpha, beta = tuple(float(v) for v in alpha), tuple(float(v) for v in beta)
    for name, vals in (("alpha", alpha), ("beta", beta)):
        if len(vals) != SIZE:
            raise ModelError(
                f"{name} needs {SIZE} values (one per {'column' if name == 'alpha' else 'row'}), got {len(vals)}"
            )
        for i, v in enumerate(vals):
            if not 0.0 <= v <= 1.0:
                raise ModelError(f"{name}[{i}] = {v} lies outside [0, 1]")
    start, goal, reset = tuple(start), tuple(goal), tuple(reset)
    if len({start, goal, reset}) < 3:
        raise ModelError(f"start {start}, goal {goal} and reset {reset} must be different cells")
    rows, rewards = {}, {}
    for y in range(SIZE):
        for x in range(SIZE):
            if (x, y) in (goal, reset):
                continue  # the goal is absorbing; the reset square is never occupied
            s = cell_id(x, y)
            for a in range(4):
                cells = outcome_cells(x, y, a)
                row: dict[int, BernsteinPoly] = {}
                for kind, (s1, s2) in (
                    ("intended", (False, False)),
                    ("cw", (True, False)),
                    ("ccw", (False, True)),
                    ("stay", (True, True)),
                ):
                    c = cells[kind]
                    target = cell_id(*(start if c == reset else c))
                    p = _bilinear(alpha[x], beta[y], s1, s2)
                    row[target] = row[target] + p if target in row else p
                rows[(s, a)] = row
                rewards[(s, a)] = -1.0
    model = HPPMDP(SIZE * SIZE, 4, rows, rewards, domain="box", dim=2, discount=1.0)
    model.info = {"alpha": alpha, "beta": beta, "start": start, "goal": goal, "reset": reset}
    return model


def make_grid5_problem(
    alpha: Sequence[float] = DEFAULT_ALPHA,
    beta: Sequence[float] = DEFAULT_BETA,
    max_steps: int = 100,
    degree_cap: int | None = None,
) -> Problem:
    """Grid5 as an episode: θ ~ U[0, 1]² per run, exact uniform prior, ``max_steps`` cut-off.

    Args:
        degree_cap: None (the seed ran Grid5 without dimension reduction) or a per-axis cap.
    """
    model = make_grid5(alpha, beta)
    model.degree_cap = degree_cap
    return Problem(
        name="grid5",
        model=model,
        prior=model.exact_belief(),
        initial_state=cell_id(*START),
        sample_hidden=lambda rng: rng.random(2).tolist(),
        max_steps=max_steps,
        timeout_is_failure=True,
        finite_horizon=False,
        info=dict(model.info),
    )


# The seed's pattern (slips growing eastward with θ1 and southward with θ2) stretched to the full
# [0, 1] range: the two routes then meet near-certain slips or none, depending on θ, and the
# value of learning θ rises from ~10 % of the clairvoyant cost (defaults) to ~40 %
# (benchmarks/chapters/ch5_value_of_learning.py; issue #17).
HARD_ALPHA = (0.0, 0.1, 0.3, 0.9, 1.0)
HARD_BETA = (1.0, 0.9, 0.3, 0.1, 0.0)


def make_grid5_hard_problem(max_steps: int = 100, degree_cap: int | None = None) -> Problem:
    """Grid5 with :data:`HARD_ALPHA` / :data:`HARD_BETA`: where learning θ changes the route."""
    p = make_grid5_problem(HARD_ALPHA, HARD_BETA, max_steps=max_steps, degree_cap=degree_cap)
    p.name = "grid5_hard"
    return p
