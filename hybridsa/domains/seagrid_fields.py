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

Every field is a dict of (ny, nx) arrays ``u, v`` (float), ``land, shoal`` (bool), plus the
keyword arguments that made it, so a run is reproducible from its config alone.
"""

from __future__ import annotations

import numpy as np

from hybridsa.domains import seagrid_currents
from hybridsa.types import ModelError

NX, NY = seagrid_currents.NX, seagrid_currents.NY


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


FIELDS = {"gyre": gyre, "strait": strait}


def make_field(name: str, **kwargs) -> dict:
    """Build field ``name`` (``gyre`` or ``strait``) with its keyword arguments."""
    if name not in FIELDS:
        raise ModelError(f"unknown SeaGrid field {name!r}; known: {sorted(FIELDS)}")
    if name == "gyre" and kwargs:
        raise ModelError(f"the gyre field takes no parameters, got {sorted(kwargs)}")
    return FIELDS[name](**kwargs)
