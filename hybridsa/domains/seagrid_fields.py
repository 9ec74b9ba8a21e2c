"""Analytic SeaGrid current fields, including ones where θ changes the route (issue #17).

On the committed double gyre (``gyre``, :mod:`hybridsa.domains.seagrid_currents`) every current
is slower than the glider (|c| <= 0.8), so a push can cancel a move but never reverse it, and
"always north" is within 0.3 steps of the clairvoyant cost: learning θ is worth little there.
This module generates fields where it is worth a lot, from closed-form formulas (no data files):

``strait`` -- a reef across the sea with two ways through (all lengths in cells, x east, y north,
cell centres at integer coordinates, the 17 × 13 grid, start (8, 0), goal (8, 12)):

* **reef**: shoal cells on the row ``y = y_reef`` except the *strait* ``|x - x_s| <= half_gap`` and
  the *western passage* ``x <= x_pass``.  Entering a shoal ends the run as a failure (grounding,
  reward ``-failure_cost``).
* **jet through the strait**, flowing south against the glider:
  ``v(x, y) = -V0 exp(-((x - x_s)/σx)²) exp(-((y - y_reef)/σy)²)``, with ``V0 > 1`` (faster than
  the glider: a push carries it two cells, :func:`hybridsa.domains.seagrid.push_cells`, so with
  probability ``(|v|/2) θ_v`` a northward move ends one cell *south*).
* **cross-current along the reef**, pushing east towards the shoals:
  ``u(x, y) = U0 exp(-((y - y_cross)/σc)²)`` for ``x > x_pass`` (zero in the western passage).
* **probe currents near the start**: a weak gyre-like swirl ``u = P0 sin(π x / (nx-1))``,
  ``v = -P0 cos(π y / (ny - 1))``-shaped terms in the first rows, which reveal θ_h and θ_v
  before the glider must choose its route.  (They are the same magnitude as the gyre field's.)

So the strait is the short route when θ_v is small (the jet rarely pushes) and a slow, dangerous
one when θ_v is large; the western passage is long but calm.  Speeds are in glider speeds
(the glider moves one cell per step); values are rounded to 3 decimals as in ``gyre``.

``ripple`` -- the seed-like field (:func:`ripple`): on ``gyre`` and ``strait`` a push has probability
``(|c|/K) θ``, linear in θ, so a small error in θ changes every transition a little.  The seed explains
its particle baselines' failures by transitions where "a slight deviation from the true parameter
values would result in significantly different transition probabilities"; ``ripple`` makes that true:
each push probability is ``A (δ + (1 - 2δ)(1 ± T_k(2θ - 1))/2)``, a Chebyshev polynomial of degree
k <= 12 (the seed's degree cap), which swings from its floor to its peak when θ moves by 1/(2k).
A reef with three channels whose jets open and close in different bands of θ_v (centre, west) or
slow the glider for some θ_h (east), probes near the start, and a current in every other sea cell.

Every field is a dict of (ny, nx) arrays ``u, v`` (float), ``land, shoal`` (bool), plus the
keyword arguments that made it, so a run is reproducible from its config alone.
"""

from __future__ import annotations

import numpy as np

from hybridsa.domains import seagrid_currents
from hybridsa.types import ModelError

NX, NY = seagrid_currents.NX, seagrid_currents.NY
#: the ripple field's largest response degree in θ: the seed's degree cap of the belief
MAX_RIPPLE_DEGREE = 12


def gyre() -> dict:
    """Today's field: the committed steady double gyre (|c| <= 0.8, no shoals)."""
    u, v, land = seagrid_currents.load(seagrid_currents.DATA)
    return {
        "u": u,
        "v": v,
        "land": land,
        "shoal": np.zeros_like(land),
        "max_push_cells": 1,
        "params": {"field": "gyre"},
    }


def strait(
    V0: float = 2.0,
    sigma_x: float = 1.2,
    sigma_y: float = 2.5,
    U0: float = 0.8,
    sigma_c: float = 1.0,
    probe: float = 0.5,
    y_reef: int = 6,
    x_strait: int = 8,
    half_gap: int = 1,
    x_pass: int = 0,
    nx: int = NX,
    ny: int = NY,
    decimals: int = 3,
) -> dict:
    """The reef-and-strait field (see the module docstring for the formulas).

    Args:
        V0: peak southward jet speed in the strait (glider speeds; <= 2).
        sigma_x, sigma_y: the jet's e-folding widths across and along the strait (cells).
        U0: peak eastward cross-current just south of the reef (<= 1).
        sigma_c: its e-folding width in y (cells), centred one row south of the reef.
        probe: speed of the weak probe currents in rows 0-2 (<= 1).
        y_reef, x_strait, half_gap, x_pass: the reef row, strait centre and half-width, and the
            last column of the western passage.

    Returns:
        ``{"u", "v": (ny, nx) float, "land", "shoal": (ny, nx) bool, "max_push_cells": 2, "params"}``.

    Raises:
        ModelError: a speed out of range or a geometry that blocks both routes.
    """
    if not 0.0 < V0 <= 2.0:
        raise ModelError(f"strait: V0 must lie in (0, 2] glider speeds (two-cell pushes at most), got {V0}")
    for name, val in (("U0", U0), ("probe", probe)):
        if not 0.0 <= val <= 1.0:
            raise ModelError(f"strait: {name} must lie in [0, 1], got {val}")
    if not (0 < y_reef < ny - 1 and 0 <= x_pass < x_strait - half_gap - 1 and x_strait + half_gap < nx):
        raise ModelError(
            f"strait: reef row {y_reef}, passage x<={x_pass} and strait {x_strait}±{half_gap} "
            f"do not fit a {nx}x{ny} grid with two separate routes"
        )
    x = np.arange(nx)[None, :].astype(float)
    y = np.arange(ny)[:, None].astype(float)
    v = -V0 * np.exp(-(((x - x_strait) / sigma_x) ** 2)) * np.exp(-(((y - y_reef) / sigma_y) ** 2))
    u = U0 * np.exp(-(((y - (y_reef - 1)) / sigma_c) ** 2)) * (x > x_pass)
    # Probe currents in the first three rows: an eastward and a northward component, so the
    # first steps inform both θ_h and θ_v (the reef row is far enough that they do not reach it).
    rows = (y <= 2).astype(float)
    u = u + probe * rows * np.sin(np.pi * x / (nx - 1))
    v = v + probe * rows * np.cos(np.pi * x / (nx - 1)) * (y >= 1)
    shoal = np.zeros((ny, nx), dtype=bool)
    shoal[y_reef, :] = True
    shoal[y_reef, : x_pass + 1] = False
    shoal[y_reef, x_strait - half_gap : x_strait + half_gap + 1] = False
    land = np.zeros((ny, nx), dtype=bool)
    u, v = np.round(np.where(shoal, 0.0, u), decimals), np.round(np.where(shoal, 0.0, v), decimals)
    u, v = np.clip(u, -2.0, 2.0), np.clip(v, -2.0, 2.0)
    params = {
        "field": "strait",
        "V0": V0,
        "sigma_x": sigma_x,
        "sigma_y": sigma_y,
        "U0": U0,
        "sigma_c": sigma_c,
        "probe": probe,
        "y_reef": y_reef,
        "x_strait": x_strait,
        "half_gap": half_gap,
        "x_pass": x_pass,
    }
    return {"u": u, "v": v, "land": land, "shoal": shoal, "max_push_cells": 2, "params": params}


def chebyshev_bernstein(k: int) -> np.ndarray:
    """Bernstein coefficients of ``T_k(2θ - 1)`` on [0, 1] (degree k), computed exactly.

    ``T_k`` is the Chebyshev polynomial of the first kind, ``T_k(cos φ) = cos(k φ)``: it swings
    between -1 and 1 k times over θ in [0, 1], the fastest any polynomial of degree k bounded by 1
    can (Markov's inequality).  Its monomial coefficients are integers, so the Bernstein ones are
    exact rationals (``b_j = Σ_{i<=j} C(j, i) / C(k, i) a_i``), rounded to float once at the end.

    Returns:
        shape (k + 1,) float, ``b_0 = T_k(-1) = (-1)^k`` and ``b_k = T_k(1) = 1`` (the end values).
    """
    from fractions import Fraction
    from math import comb

    if k < 1:
        raise ModelError(f"ripple: a response degree must be >= 1, got {k}")
    t0, t1 = [1], [0, 1]  # power coefficients of T_0, T_1 in x
    for _ in range(k - 1):  # T_{n+1} = 2x T_n - T_{n-1}
        t2 = [0] + [2 * c for c in t1]
        for i, c in enumerate(t0):
            t2[i] -= c
        t0, t1 = t1, t2
    mono = [0] * (k + 1)  # power coefficients in θ of T_k(2θ - 1)
    for i, c in enumerate(t1):
        for j in range(i + 1):
            mono[j] += c * comb(i, j) * 2**j * (-1) ** (i - j)
    bern = [sum(Fraction(comb(j, i), comb(k, i)) * mono[i] for i in range(j + 1)) for j in range(k + 1)]
    return np.array([float(b) for b in bern])


def ripple_response(k: int, sign: int = 1, amplitude: float = 0.9, floor: float = 0.02) -> np.ndarray:
    """Bernstein coefficients (shape (k + 1,)) of the push probability ``ρ(θ)`` of the ``ripple`` field:

    ``ρ(θ) = A (δ + (1 - 2δ) (1 + s T_k(2θ - 1)) / 2)``, with A = ``amplitude``, δ = ``floor``, s = ``sign``.

    It lies in ``[A δ, A (1 - δ)]`` and swings across that range k times in θ: a change of ``1/(2k)`` in θ
    (0.04 at k = 12) moves it from its floor to its peak.  The floor keeps every transition probability
    away from 0, so the monomial form the search and the particle likelihoods evaluate (whose
    coefficients reach ~1e8 at k = 12, round-off ~3e-8) never rounds a probability below 0.
    """
    if sign not in (1, -1):
        raise ModelError(f"ripple: sign must be +1 or -1, got {sign}")
    if not (0.0 < amplitude <= 1.0 and 0.0 < floor < 0.5):
        raise ModelError(f"ripple: need 0 < amplitude <= 1 and 0 < floor < 0.5, got {amplitude}, {floor}")
    return amplitude * (floor + (1.0 - 2.0 * floor) * (1.0 + sign * chebyshev_bernstein(k)) / 2.0)


def ripple(
    lanes_x: tuple = (2, 8, 14),
    reef_rows: tuple = (5, 7),
    k_centre: int = 12,
    k_west: int = 9,
    k_east: int = 11,
    k_probe_h: tuple = (7, 10),
    amplitude: float = 0.9,
    probe_amplitude: float = 0.6,
    background: float = 0.8,
    floor: float = 0.02,
    nx: int = NX,
    ny: int = NY,
) -> dict:
    """The seed-like field: currents whose effect on the glider is a degree-<=12 polynomial of θ.

    The seed explains BAMCP-G's 85-100 % failures on SeaGrid by transitions "more sensitive to
    variation in the parameter values", so that "a slight deviation from the true parameter values
    would result in significantly different transition probabilities".  With the seed's Example 1
    (linear in θ, the ``gyre`` and ``strait`` fields) that is not so.  Here every push probability is
    :func:`ripple_response`, ``A (δ + (1 - 2δ)(1 ± T_k(2θ - 1))/2)`` of degree k <= 12 (the seed's
    degree cap), which an error of 1/(2k) in θ takes from its floor to its peak.  This is a constructed
    stress field for that mechanism, not a model of real currents.

    Geometry (17 × 13, start (8, 0), goal (8, 12), x east, y north): a reef of land fills rows
    ``reef_rows[0]..reef_rows[1]`` except three one-cell channels at ``lanes_x`` (west, centre, east):

    * **centre channel** (x = 8): a southward jet of twice the glider's speed (a push carries it two
      cells, so a northward move ends one cell south), push probability ρ_c(θ_v) of degree ``k_centre``.
      Where ρ_c > 1/2 the glider loses ground on average: the short route is closed.
    * **west channel** (x = 2): the same kind of jet, degree ``k_west`` and the opposite sign, so it is
      closed for other θ_v.
    * **east channel** (x = 14): an eastward jet of twice the glider's speed against the channel's
      eastern wall, push probability ρ_e(θ_h) of degree ``k_east``: a pushed northward move ends on the
      wall (the glider stays) in the reef's first rows, and two cells east of the exit in its last row.
      Never closed, but up to 1/(1 - A (1 - δ)) = 8.5 steps per cell.
    * **probes** on the way north from the start, one current component per cell (1 glider speed,
      amplitude ``probe_amplitude``): (8, 1) eastward, θ_h, degree ``k_probe_h[0]``; (8, 2) southward,
      θ_v, the centre channel's response; (8, 3) westward, θ_h, degree ``k_probe_h[1]``; (8, 4)
      southward, θ_v, the west channel's response.  They show a learner which channel is open before
      it must choose.
    * **background**: every other sea cell carries a current of 1 glider speed and one component
      (u where x + y is even, eastward on even rows; v where it is odd, northward on even columns), push
      probability of amplitude ``background``, degree ``5 + (3⌊x/2⌋ + 5y) mod 8`` (5..12) and sign
      alternating in pairs of columns and in rows: every step is a sharp observation of θ_h or θ_v, as
      on the seed's forecast currents, and neighbouring cells resonate at different θ.  0 disables it.

    Each cell has at most one current component, so every outcome polynomial depends on θ_h or θ_v
    alone: the exact posterior stays a product of two 1-D densities and the monomial form has at most
    k + 1 terms per outcome.

    Returns:
        ``{"u", "v": (ny, nx) float, "land", "shoal": (ny, nx) bool, "response_h", "response_v":
        {(x, y): (k + 1,) Bernstein coefficients of the push probability}, "degree_h", "degree_v":
        (ny, nx) int (0 where no current), "max_push_cells": 2, "params"}``.

    Raises:
        ModelError: a degree outside 1..12, or a geometry that does not fit the grid.
    """
    # Hydra hands sequences over as ListConfig: plain ints from here on.
    lanes_x, reef_rows, k_probe_h = (tuple(int(v) for v in seq) for seq in (lanes_x, reef_rows, k_probe_h))
    if len(lanes_x) != 3 or len(reef_rows) != 2 or len(k_probe_h) != 2:
        raise ModelError(
            f"ripple: need 3 lanes_x, 2 reef_rows and 2 k_probe_h, got {lanes_x}, {reef_rows}, {k_probe_h}"
        )
    degrees = {"k_centre": k_centre, "k_west": k_west, "k_east": k_east, "k_probe_h": k_probe_h}
    for name, ks in degrees.items():
        for k in ks if isinstance(ks, tuple) else (ks,):
            if not 1 <= int(k) <= MAX_RIPPLE_DEGREE:
                raise ModelError(f"ripple: {name} = {k}: degrees must lie in 1..{MAX_RIPPLE_DEGREE} (the degree cap)")
    lo, hi = reef_rows
    xw, xc, xe = lanes_x
    if not (0 < xw < xc < xe < nx - 1 and 4 < lo <= hi < ny - 2 and xc == nx // 2):
        raise ModelError(f"ripple: channels {lanes_x} and reef rows {reef_rows} do not fit a {nx}x{ny} grid")
    u, v = np.zeros((ny, nx)), np.zeros((ny, nx))
    land = np.zeros((ny, nx), dtype=bool)
    deg_h, deg_v = np.zeros((ny, nx), dtype=int), np.zeros((ny, nx), dtype=int)
    resp_h: dict = {}
    resp_v: dict = {}

    def put(resp, deg, x, y, k, sign, amp):
        resp[(x, y)], deg[y, x] = ripple_response(int(k), sign, amp, floor), int(k)

    land[lo : hi + 1, :] = True
    for y in range(lo, hi + 1):
        land[y, [xw, xc, xe]] = False
        v[y, xc], v[y, xw], u[y, xe] = -2.0, -2.0, 2.0
        put(resp_v, deg_v, xc, y, k_centre, 1, amplitude)
        put(resp_v, deg_v, xw, y, k_west, -1, amplitude)
        put(resp_h, deg_h, xe, y, k_east, 1, amplitude)
    # Probes: the centre and west channels' own θ_v responses, and two θ_h responses.
    for y, (comp, k, sign) in {
        1: ("u", k_probe_h[0], 1),
        2: ("v", k_centre, 1),
        3: ("u", k_probe_h[1], -1),
        4: ("v", k_west, -1),
    }.items():
        if comp == "u":
            u[y, xc] = 1.0 if sign > 0 else -1.0
            put(resp_h, deg_h, xc, y, k, sign, probe_amplitude)
        else:
            v[y, xc] = -1.0
            put(resp_v, deg_v, xc, y, k, sign, probe_amplitude)
    # Background: every other sea cell gets a current of one component (the seed's forecast covers the
    # whole sea, so every step of a run is an observation), u and v on a checkerboard, the degree
    # cycling through 5..12 and the response's sign alternating, so that neighbouring cells resonate at
    # different θ and a run's observations do not all alias alike.
    if background > 0:
        for y in range(ny):
            for x in range(nx):
                if land[y, x] or u[y, x] or v[y, x]:
                    continue
                k = 5 + (3 * (x // 2) + 5 * y) % 8  # both u and v cells get every degree 5..12 (not one parity)
                sign = 1 if (x // 2 + y) % 2 == 0 else -1
                if (x + y) % 2 == 0:
                    u[y, x] = 1.0 if y % 2 == 0 else -1.0
                    put(resp_h, deg_h, x, y, k, sign, background)
                else:
                    v[y, x] = 1.0 if x % 2 == 0 else -1.0
                    put(resp_v, deg_v, x, y, k, sign, background)
    params = {
        "field": "ripple",
        "lanes_x": list(lanes_x),
        "reef_rows": list(reef_rows),
        "k_centre": k_centre,
        "k_west": k_west,
        "k_east": k_east,
        "k_probe_h": list(k_probe_h),
        "amplitude": amplitude,
        "probe_amplitude": probe_amplitude,
        "background": background,
        "floor": floor,
    }
    return {
        "u": u,
        "v": v,
        "land": land,
        "shoal": np.zeros_like(land),
        "response_h": resp_h,
        "response_v": resp_v,
        "degree_h": deg_h,
        "degree_v": deg_v,
        "max_push_cells": 2,
        "params": params,
    }


FIELDS = {"gyre": gyre, "strait": strait, "ripple": ripple}


def make_field(name: str, **kwargs) -> dict:
    """Build field ``name`` (``gyre``, ``strait`` or ``ripple``) with its keyword arguments."""
    if name not in FIELDS:
        raise ModelError(f"unknown SeaGrid field {name!r}; known: {sorted(FIELDS)}")
    if name == "gyre" and kwargs:
        raise ModelError(f"the gyre field takes no parameters, got {sorted(kwargs)}")
    return FIELDS[name](**kwargs)
