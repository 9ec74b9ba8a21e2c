"""SeaGrid (seed Ch.5, Example 1 and Table 1): a glider crossing currents of unknown effect.

A 17×13 grid of sea and land; cell ``(x, y)`` (x east, y north) has state id ``17 y + x``.  The
eastward and northward current speeds ``u(x, y)``, ``v(x, y)`` (m/s, |·| ≤ 1) are known; how
strongly they move the glider is not: θ = (θ_h, θ_v), independent, uniform on [0, 1].  Actions:
0 north, 1 east, 2 south, 3 west, 4 drift.  Every step costs 1; the goal ends the episode; the
seed halted runs after 75 steps and counted them as failures.

Outcomes (seed Example 1).  The horizontal and vertical effects are independent: with
probability ``|u| θ_h`` the current adds one cell ``sign(u)`` to the glider's east-west move, and
with probability ``|v| θ_v`` one cell ``sign(v)`` to its north-south move.  So an action has up
to four outcomes, each a product of a θ_h factor and a θ_v factor.  A move onto land or off the
grid leaves the glider where it is; outcomes reaching the same cell are summed.

Worked example (the seed's): a current pushing 0.3 m/s against a westward move and 0.6 m/s
north, action west:

* stationary: ``0.3 θ_h (1 - 0.6 θ_v)``      * west: ``(1 - 0.3 θ_h)(1 - 0.6 θ_v)``
* north: ``0.3 θ_h · 0.6 θ_v``                * north-west: ``(1 - 0.3 θ_h) · 0.6 θ_v``

They sum to 1 for every θ.  The seed quotes this current as "-0.3 m/s"; its four polynomials
need the horizontal push to cancel the westward move, i.e. an eastward current, which is
``u = +0.3`` in our east-positive convention (tests/domains/test_seagrid.py checks the four
polynomials).  A current along the move carries the glider two cells (the displacement is not
clipped), so currents can help as well as hinder.

The belief is factored into the groups {θ_h} and {θ_v}: a product outcome is a
:class:`FactoredPoly` and keeps the posterior a product of two 1-D Bernstein densities; a
summed outcome (a blocked move) is factored too when its coefficient matrix has rank one, and
otherwise is a dense polynomial that merges the groups.  The seed capped the degree at 12.

The currents are a documented stand-in for the seed's Copernicus forecasts
(:mod:`hybridsa.domains.seagrid_currents`, a steady double gyre scaled to 0.8 m/s).

Beyond the seed (issue #17; :func:`make_seagrid_field_problem`, fields in
:mod:`hybridsa.domains.seagrid_fields`): a current faster than the glider (``1 < |c| <= 2``,
``max_push_cells=2``) pushes ``K = 2`` cells with probability ``(|c|/2) θ`` (:func:`push_cells`),
so a push can reverse a move; and **shoal** cells end the run as a failure (absorbing, reward
``-failure_cost``; ``model.info["failure_states"]``).  With the defaults (``max_push_cells=1``,
no shoals) the model is exactly the seed's.
"""

from __future__ import annotations

import math

import numpy as np

from hybridsa.beliefs.bernstein import BernsteinPoly, FactoredPoly
from hybridsa.domains import seagrid_currents
from hybridsa.models.hppmdp import HPPMDP
from hybridsa.types import ModelError, Problem

NORTH, EAST, SOUTH, WEST, DRIFT = 0, 1, 2, 3, 4
ACTION_NAMES = ("north", "east", "south", "west", "drift")
MOVES = ((0, 1), (1, 0), (0, -1), (-1, 0), (0, 0))
START, GOAL = (8, 0), (8, 12)
_RANK_TOL = 1e-12


def push_cells(speed: float) -> int:
    """Cells a push of this current moves the glider: ``ceil(|speed|)``, at least 1.

    The glider moves one cell per step, so a current of speed ``c`` (in glider speeds) pushes
    ``K = ceil(|c|)`` cells with probability ``|c| θ / K``: the expected push is ``c θ`` (the seed's
    linear effect) and the probability stays in [0, 1].  For ``|c| <= 1`` this is the seed's
    Example 1 unchanged; a jet with ``|c| > 1`` pushes two cells and can reverse a move.
    """
    return max(1, int(np.ceil(abs(speed) - 1e-12)))


def _axis_factor(speed: float, pushed: bool, response=None) -> BernsteinPoly:
    """``(|speed|/K) θ`` (pushed) or ``1 - (|speed|/K) θ``, K = push_cells(speed): a degree-1 poly.

    With ``response`` (shape (n+1,), the Bernstein coefficients of a push probability ``ρ(θ)`` of degree n)
    the factor is ``ρ(θ)`` or ``1 - ρ(θ)`` instead of the seed's linear effect.
    """
    if response is not None:
        r = np.asarray(response, dtype=float)
        return BernsteinPoly(r if pushed else 1.0 - r, "box", 1)
    c = abs(speed) / push_cells(speed)
    return BernsteinPoly([0.0, c] if pushed else [1.0, 1.0 - c], "box", 1)


def _as_factored(p: BernsteinPoly) -> BernsteinPoly | FactoredPoly:
    """A 2-D box poly whose coefficient matrix has rank one, as a product θ_h-factor × θ_v-factor."""
    u, sig, vt = np.linalg.svd(p.coeffs)
    if sig.size > 1 and sig[1] > _RANK_TOL * max(sig[0], 1.0):
        return p
    a, b = u[:, 0] * sig[0], vt[0]
    if a.sum() < 0:  # the pair is defined up to a common sign; keep both factors non-negative
        a, b = -a, -b
    return FactoredPoly({(0,): BernsteinPoly(a, "box", 1), (1,): BernsteinPoly(b, "box", 1)}, 2)


class SeaGrid:
    """The grid geometry and currents, and the builder of the HP²-MDP.

    Args:
        u, v: (ny, nx) eastward / northward current speeds in glider speeds (the seed's m/s with a
            1 m/s glider), ``|·| <= max_push_cells``.
        land: (ny, nx) boolean land mask (a move onto land leaves the glider where it is).
        start, goal: sea cells (x, y).
        shoal: optional (ny, nx) boolean mask of sea cells where the glider runs aground: entering
            one ends the run (an absorbing state) with reward ``-failure_cost``.
        failure_cost: the grounding penalty (default 75, the cost of a run that times out).
        max_push_cells: the largest push allowed (1: the seed's model, |current| <= 1; 2: jets up
            to twice the glider's speed, pushing two cells, see :func:`push_cells`).
        response_h, response_v: optional ``{(x, y): coeffs (n+1,)}``: in those cells the probability
            that the current pushes the glider along x (y) is the degree-n Bernstein polynomial
            ``coeffs`` of θ_h (θ_v), replacing the seed's linear ``(|c|/K) θ``
            (:mod:`hybridsa.domains.seagrid_fields`, ``ripple``); the current's sign and
            :func:`push_cells` still give the push's direction and length.  Cells not listed (and
            None, the default) keep the seed's linear effect.
    """

    def __init__(
        self,
        u,
        v,
        land,
        start=START,
        goal=GOAL,
        shoal=None,
        failure_cost: float = 75.0,
        max_push_cells: int = 1,
        response_h=None,
        response_v=None,
    ):
        self.u, self.v = np.asarray(u, dtype=float), np.asarray(v, dtype=float)
        self.land = np.asarray(land, dtype=bool)
        if not (self.u.shape == self.v.shape == self.land.shape) or self.u.ndim != 2:
            raise ModelError(
                f"u, v and land must share one (ny, nx) shape, got {self.u.shape}, {self.v.shape}, {self.land.shape}"
            )
        self.ny, self.nx = self.u.shape
        self.max_push_cells, self.failure_cost = int(max_push_cells), float(failure_cost)
        if self.max_push_cells < 1:
            raise ModelError(f"max_push_cells must be >= 1, got {max_push_cells}")
        for name, arr in (("u", self.u), ("v", self.v)):
            bad = np.argwhere(~np.isfinite(arr) | (np.abs(arr) > self.max_push_cells))
            if len(bad):
                y, x = bad[0]
                raise ModelError(
                    f"current {name}[y={y}, x={x}] = {arr[y, x]} m/s: |speed| must be <= "
                    f"{self.max_push_cells} (max_push_cells; speed/K is a push probability)"
                )
        self.shoal = np.zeros_like(self.land) if shoal is None else np.asarray(shoal, dtype=bool)
        if self.shoal.shape != self.land.shape:
            raise ModelError(f"shoal mask must have shape {self.land.shape}, got {self.shoal.shape}")
        if np.any(self.shoal & self.land):
            y, x = np.argwhere(self.shoal & self.land)[0]
            raise ModelError(f"cell (x={x}, y={y}) is both land and shoal")
        if not (math.isfinite(self.failure_cost) and self.failure_cost >= 0):
            raise ModelError(f"failure_cost must be finite and >= 0, got {failure_cost}")
        self.response: list[dict] = []
        for name, resp in (("response_h", response_h), ("response_v", response_v)):
            table = {}
            for (x, y), c in (resp or {}).items():
                c = np.asarray(c, dtype=float)
                if not (0 <= x < self.nx and 0 <= y < self.ny) or c.ndim != 1 or c.size < 2:
                    raise ModelError(
                        f"{name}[{(x, y)}]: needs a cell of the {self.nx}x{self.ny} grid and 1-D Bernstein "
                        f"coefficients of degree >= 1, got shape {c.shape}"
                    )
                table[(int(x), int(y))] = c
            self.response.append(table)
        self.start, self.goal = tuple(start), tuple(goal)
        for name, (x, y) in (("start", self.start), ("goal", self.goal)):
            if not (0 <= x < self.nx and 0 <= y < self.ny) or self.land[y, x] or self.shoal[y, x]:
                raise ModelError(
                    f"{name} {(x, y)} must be a sea cell (not land or shoal) inside the {self.nx}x{self.ny} grid"
                )

    def cell_id(self, x: int, y: int) -> int:
        return y * self.nx + x

    def cell_of(self, s: int) -> tuple[int, int]:
        return s % self.nx, s // self.nx

    def is_sea(self, x: int, y: int) -> bool:
        return 0 <= x < self.nx and 0 <= y < self.ny and not self.land[y, x]

    def outcomes(self, x: int, y: int, a: int) -> list[tuple[tuple[int, int], bool, bool]]:
        """``[(target cell, pushed horizontally, pushed vertically)]`` of action ``a`` at (x, y).

        Axes with zero current have no push outcome; a blocked target becomes (x, y).
        """
        ax, ay = MOVES[a]
        u, v = self.u[y, x], self.v[y, x]
        out = []
        kh, kv = push_cells(u) * int(np.sign(u)), push_cells(v) * int(np.sign(v))
        for ph in (False, True) if u != 0.0 else (False,):
            for pv in (False, True) if v != 0.0 else (False,):
                # Only the end cell is checked (a two-cell push jumps the cell between), as a
                # one-cell move onto land is: it leaves the glider where it is.
                tx = x + ax + (kh if ph else 0)
                ty = y + ay + (kv if pv else 0)
                out.append(((tx, ty) if self.is_sea(tx, ty) else (x, y), ph, pv))
        return out

    def outcome_polys(self, x: int, y: int, a: int) -> dict[int, BernsteinPoly | FactoredPoly]:
        """``{s2: T((x, y), a, s2)(θ)}``: FactoredPoly where the outcome is a product."""
        u, v = self.u[y, x], self.v[y, x]
        rh, rv = (None if speed == 0.0 else r.get((x, y)) for r, speed in zip(self.response, (u, v)))
        acc: dict[int, list] = {}
        for cell, ph, pv in self.outcomes(x, y, a):
            acc.setdefault(self.cell_id(*cell), []).append((ph, pv))
        row = {}
        for s2, parts in acc.items():
            if len(parts) == 1:
                ph, pv = parts[0]
                row[s2] = FactoredPoly({(0,): _axis_factor(u, ph, rh), (1,): _axis_factor(v, pv, rv)}, 2)
            else:
                dense = BernsteinPoly.constant(0.0, "box", 2)
                for ph, pv in parts:
                    dense = dense + BernsteinPoly(
                        np.outer(_axis_factor(u, ph, rh).coeffs, _axis_factor(v, pv, rv).coeffs), "box", 2
                    )
                row[s2] = _as_factored(dense)
        return row

    def model(self, degree_cap: int | None = 12, reduce_method: str = "positive") -> HPPMDP:
        """The HP²-MDP (S = nx·ny, A = 5, θ on [0, 1]², factored groups {θ_h}, {θ_v})."""
        rows, rewards, outcome_rewards = {}, {}, {}
        shoals = {self.cell_id(int(x), int(y)) for y, x in np.argwhere(self.shoal)}
        for y in range(self.ny):
            for x in range(self.nx):
                if self.land[y, x] or self.shoal[y, x] or (x, y) == self.goal:
                    continue  # land is never occupied; the goal and the shoals are absorbing
                s = self.cell_id(x, y)
                for a in range(len(MOVES)):
                    rows[(s, a)] = self.outcome_polys(x, y, a)
                    rewards[(s, a)] = -1.0
                    for s2 in rows[(s, a)]:
                        if s2 in shoals and self.failure_cost:
                            outcome_rewards[(s, a, s2)] = -self.failure_cost
        m = HPPMDP(
            self.nx * self.ny,
            len(MOVES),
            rows,
            rewards,
            outcome_rewards=outcome_rewards,
            domain="box",
            dim=2,
            discount=1.0,
            groups=[[0], [1]],
            degree_cap=degree_cap,
            reduce_method=reduce_method,
        )
        m.info = {
            "start": self.start,
            "goal": self.goal,
            "nx": self.nx,
            "ny": self.ny,
            "failure_states": sorted(shoals),
            "failure_cost": self.failure_cost,
        }
        return m


def make_seagrid_problem(
    max_steps: int = 75,
    degree_cap: int | None = 12,
    reduce_method: str = "positive",
    start=START,
    goal=GOAL,
    currents: str | None = None,
) -> Problem:
    """SeaGrid as an episode: θ ~ U[0, 1]² per run, factored uniform prior, 75-step limit.

    Args:
        degree_cap: the exact belief's per-parameter degree cap (seed: 12); None: no reduction.
        reduce_method: ``'positive'`` (default, keeps exact mixture sampling) or ``'ols'`` (seed).
        currents: path of a current-field JSON (default: the committed double gyre).
    """
    u, v, land = seagrid_currents.load(currents or seagrid_currents.DATA)
    grid = SeaGrid(u, v, land, start, goal)
    model = grid.model(degree_cap, reduce_method)
    return _problem("seagrid", model, grid, max_steps)


def make_seagrid_field_problem(
    field: str = "strait",
    max_steps: int = 75,
    degree_cap: int | None = 12,
    reduce_method: str = "positive",
    start=START,
    goal=GOAL,
    failure_cost: float = 75.0,
    reduce_every: int | None = None,
    reduce_to=None,
    **field_kwargs,
) -> Problem:
    """SeaGrid on an analytic field of :mod:`hybridsa.domains.seagrid_fields` (issue #17).

    Args:
        field: ``'gyre'`` (today's field: the same model as :func:`make_seagrid_problem`),
            ``'strait'`` (a reef with a jet faster than the glider; shoals end a run as a failure) or
            ``'ripple'`` (push probabilities of degree up to 12 in θ, so a small error in θ changes them
            a lot: the seed's account of why particles fail on SeaGrid).
        failure_cost: reward ``-failure_cost`` on grounding (default 75, a timed-out run's cost).
        reduce_every, reduce_to: the seed's scheduled reduction (every k updates down to
            ``reduce_to``, see :class:`~hybridsa.beliefs.PolynomialBelief`); None: cap only.
        field_kwargs: the field generator's parameters (e.g. ``V0=1.8``).

    Returns:
        a Problem named ``seagrid_<field>``; ``info["failure_states"]`` lists the shoal states
        (a run that ends there is a failure; the episode runner sees ``done``, so a report must
        read the final state to count it).
    """
    from hybridsa.domains import seagrid_fields

    f = seagrid_fields.make_field(field, **field_kwargs)
    grid = SeaGrid(
        f["u"],
        f["v"],
        f["land"],
        start,
        goal,
        shoal=f["shoal"],
        failure_cost=failure_cost,
        max_push_cells=f["max_push_cells"],
        response_h=f.get("response_h"),
        response_v=f.get("response_v"),
    )
    model = grid.model(degree_cap, reduce_method)
    model.reduce_every, model.reduce_to = reduce_every, reduce_to
    model.info["field"] = dict(f["params"])
    return _problem(f"seagrid_{field}", model, grid, max_steps)


def _problem(name: str, model, grid, max_steps: int) -> Problem:
    """The SeaGrid Problem: exact prior, start cell, θ uniform on the box, a timeout is a failure."""
    return Problem(
        name=name,
        model=model,
        prior=model.exact_belief(),
        initial_state=grid.cell_id(*grid.start),
        sample_hidden=lambda rng: rng.random(2).tolist(),
        max_steps=max_steps,
        timeout_is_failure=True,
        finite_horizon=False,
        info=dict(model.info),
    )
