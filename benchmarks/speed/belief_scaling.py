"""How exact polynomial beliefs and particle beliefs scale with the number N of latent parameters.

Two likelihood families over theta in [0,1]^N (uniform prior), simulated from a seeded true theta;
every belief sees the same observations:

* **separable** (seed Ch.5 Example 1): observation t is a joint outcome y in {0,1}^N with
  ``P(y | theta) = prod_i f_i(theta_i)``, ``f_i = c_i theta_i`` if ``y_i = 1`` else ``1 - c_i theta_i``,
  ``c_i = k/20``, k uniform in 4..20.  The exact belief is factored (one 1-D group per parameter).
* **coupled**: observation t is one bit on the edge ``(e, e+1)``, ``e = t mod (N-1)``, with
  ``P(y=1 | theta) = alpha theta_e + beta theta_{e+1}`` (alpha, beta = k/20, k in 2..10); N = 1 uses
  ``(alpha + beta) theta_1``.  Each likelihood is linear in two parameters at once, so the exact
  belief merges all parameters into one dense Bernstein tensor of size ``prod_i (deg_i + 1)``.
  Where that tensor would exceed ``--dense-limit`` coefficients at the last t, the belief runs
  with ``degree_cap=12`` and OLS reduction (the positive NNLS reduction solves a dense
  ``13^N x 13^N`` Kronecker system: infeasible from N = 4), and its error is what the cap costs.
  Capped runs cost ~1 s per update at N = 6, so they use ``--poly-dense-seeds`` seeds (default 1).

References (the posterior mean, per seed and t):

* separable: exact rational arithmetic -- the 1-D posterior of theta_i is a product of integer
  linear factors ``k theta`` / ``20 - k theta``; the mean is ``sum a_j/(j+2) / sum a_j/(j+1)``
  with Python integers and Fractions.
* coupled: the posterior is a chain graphical model; the marginals come from sum-product over
  Gauss-Legendre nodes with ``q = max_deg/2 + 2`` nodes per axis, which integrates the
  polynomial posterior exactly, so only float64 rounding (log-domain, ~1e-13) remains.  This code
  path shares nothing with the Bernstein code (tests/benchmarks/test_belief_scaling.py checks it
  against the uncapped PolynomialBelief and mpmath quadrature).

Measured per (family, N, t):

* error: ``max_i |E[theta_i] - reference_i|`` after t observations (median over seeds);
* update time: wall time of ``belief.update`` summed over the first t observations ("time" in
  the speedup; ``ms/upd`` in the table is that sum / t);
* sample time: wall time of ``belief.sample(rng, 1000)`` on the belief after t observations.

Both times are, per seed, the smallest of ``--timing-repeats`` identical runs (default 3 with ``--quick``,
else 1), for the polynomial belief and for the particle beliefs at the M the search settled on (the search
itself times each M once); then the median over seeds.  The machine's CPU cores are shared, and one
burst of other work can inflate a ~10 ms polynomial run several times over.

Particles (WeightedParticles = BAMCP-G, ParticleFilter = BAMCP-PF with ESS-triggered resampling)
search M over a geometric grid for the smallest M whose median error over the seeds is at most
``max(polynomial error, 0.01)``.  One run of t_max updates serves every t (the checkpoints are
nested); an M stops early once more than half of the seeds miss every still-open target, and a
search stops after ``--search-budget`` seconds (marked ``budget`` / ``>M``).

Last line printed: ``speedup_at_N3=<particle time / polynomial time at equal error, separable,
t = 50>``, where particle time is that of the faster particle belief at its M*; when neither
reaches the target the largest M run is used and the value is a lower bound (the JSON says so).

Polynomial backends (``--backend``): ``compiled`` (numba kernels, PolynomialBelief's default) or
``python`` (the numpy reference) for the rows, errors and speedup; ``both`` (default) uses compiled and
also times the python backend on the same data (table column ``py ms/upd``, the line
``speedup_at_N3_python=`` and a table of per-update times on a 2-D degree-12 group).  Before any timing
each backend runs a few warm-up updates, so loading (or compiling) the kernels is not counted.

    python benchmarks/speed/belief_scaling.py --quick      # N = 1..4, t = 10, 50, 5 seeds (~2 min)
    python benchmarks/speed/belief_scaling.py              # N = 1..6, t = 10, 50, 200, 20 seeds (~35 min)
    python benchmarks/speed/belief_scaling.py --report benchmarks/results/belief_scaling.json   # re-print, redraw
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import tempfile
import time
from fractions import Fraction

import numpy as np
from scipy.special import logsumexp

from hybridsa.beliefs import BernsteinPoly, FactoredPoly, ParticleFilter, PolynomialBelief, WeightedParticles

DEN = 20  # coefficients are k / DEN, so the separable reference is exact integer arithmetic
SEP_K = (4, 20)
CPL_K = (2, 10)
FAMILIES = ("separable", "coupled")
CAP = 12


# ---------------------------------------------------------------------------- data
def simulate(family: str, n: int, seed: int, t_max: int) -> dict:
    """Seeded true theta (n,) and t_max observations of ``family`` (integer coefficients k)."""
    rng = np.random.default_rng([seed, FAMILIES.index(family), n])
    theta = rng.random(n)
    if family == "separable":
        k = rng.integers(SEP_K[0], SEP_K[1] + 1, size=(t_max, n))
        y = rng.random((t_max, n)) < k / DEN * theta
        return {"theta": theta, "k": k, "y": y}
    e = np.arange(t_max) % max(n - 1, 1)
    a, b = e, np.minimum(e + 1, n - 1)
    k = rng.integers(CPL_K[0], CPL_K[1] + 1, size=(t_max, 2))
    p = (k[:, 0] * theta[a] + k[:, 1] * theta[b]) / DEN
    return {"theta": theta, "k": k, "y": rng.random(t_max) < p, "a": a, "b": b}


def particle_likelihood(family: str, data: dict):
    """``likelihood(s, a, s2=t, o, thetas (M, N)) -> (M,)`` of observation t."""
    if family == "separable":
        v_all = data["k"] / DEN * np.where(data["y"], 1.0, -1.0)
        u_all = np.where(data["y"], 0.0, 1.0)

        def lik(s, a, t, o, th):
            return np.prod(th * v_all[t] + u_all[t], axis=1)  # f_i = u_i + v_i theta_i

        return lik
    al, be = data["k"][:, 0] / DEN, data["k"][:, 1] / DEN

    def lik(s, a, t, o, th):
        p = al[t] * th[:, data["a"][t]] + be[t] * th[:, data["b"][t]]
        return p if data["y"][t] else 1.0 - p

    return lik


def poly_likelihood(family: str, n: int, data: dict):
    """``likelihood(s, a, s2=t, o) -> FactoredPoly`` of observation t (Bernstein factors cached)."""
    cache: dict = {}

    def factor(key, make):
        if key not in cache:
            cache[key] = make()
        return cache[key]

    if family == "separable":

        def lik(s, a, t, o):
            fs = []
            for i in range(n):
                k, y = int(data["k"][t, i]), bool(data["y"][t, i])
                c = k / DEN
                fs.append(((i,), factor((k, y), lambda c=c, y=y: BernsteinPoly([0.0, c] if y else [1.0, 1.0 - c]))))
            return FactoredPoly(fs, n)

        return lik

    def lik(s, a, t, o):
        ka, kb, y = int(data["k"][t, 0]), int(data["k"][t, 1]), bool(data["y"][t])
        if n == 1:
            c = (ka + kb) / DEN
            return FactoredPoly(
                [((0,), factor((ka + kb, y), lambda: BernsteinPoly([0.0, c] if y else [1.0, 1.0 - c])))], 1
            )
        lin = factor((ka, kb, True), lambda: BernsteinPoly.linear(0.0, [ka / DEN, kb / DEN]))
        poly = lin if y else factor((ka, kb, False), lambda: 1.0 - lin)
        e = int(data["a"][t])
        return FactoredPoly([((e, e + 1), poly)], n)

    return lik


def degrees(family: str, n: int, data: dict, t: int) -> np.ndarray:
    """Per-parameter degree of the exact posterior after t observations, shape (n,)."""
    if family == "separable" or n == 1:
        return np.full(n, t)
    return np.bincount(np.concatenate([data["a"][:t], data["b"][:t]]), minlength=n)


# ---------------------------------------------------------------------------- references
def separable_reference(data: dict, checkpoints) -> np.ndarray:
    """Exact posterior means of the separable family, shape (len(checkpoints), N)."""
    t_max, n = data["k"].shape
    out = np.empty((len(checkpoints), n))
    lcm = math.lcm(*range(1, t_max + 3))
    for i in range(n):
        poly = [1]  # integer monomial coefficients of prod_j (k_j theta) or (DEN - k_j theta)
        for t in range(t_max):
            k = int(data["k"][t, i])
            poly = _times_linear(poly, 0, k) if data["y"][t, i] else _times_linear(poly, DEN, -k)
            if t + 1 in checkpoints:
                num = sum(c * (lcm // (j + 2)) for j, c in enumerate(poly))
                den = sum(c * (lcm // (j + 1)) for j, c in enumerate(poly))
                out[checkpoints.index(t + 1), i] = float(Fraction(num, den))
    return out


def _times_linear(poly: list[int], c0: int, c1: int) -> list[int]:
    """Coefficients of ``poly(theta) * (c0 + c1 theta)`` (exact integers)."""
    out = [0] * (len(poly) + 1)
    for j, c in enumerate(poly):
        out[j] += c0 * c
        out[j + 1] += c1 * c
    return out


def coupled_reference(data: dict, checkpoints) -> np.ndarray:
    """Posterior means of the coupled family by exact Gauss-Legendre sum-product on the chain."""
    n = len(data["theta"])
    out = np.empty((len(checkpoints), n))
    al, be = data["k"][:, 0] / DEN, data["k"][:, 1] / DEN
    for ci, t in enumerate(checkpoints):
        q = int(degrees("coupled", n, data, t).max()) // 2 + 2  # 2q-1 >= deg+1: exact
        x, w = np.polynomial.legendre.leggauss(q)
        x, logw = 0.5 * (x + 1.0), np.log(0.5 * w)
        y = data["y"][:t]
        if n == 1:
            p = (al[:t] + be[:t])[:, None] * x[None, :]
            logp = logw + np.where(y[:, None], np.log(p), np.log1p(-p)).sum(0)
            m = np.exp(logp - logp.max())
            out[ci] = (m @ x) / m.sum()
            continue
        pots = np.zeros((n - 1, q, q))  # log potential of edge e on (x_e, x_{e+1})
        for j in range(t):
            p = al[j] * x[:, None] + be[j] * x[None, :]
            pots[data["a"][j]] += np.log(p) if y[j] else np.log1p(-p)
        fwd, bwd = [np.zeros(q)], [np.zeros(q)]
        for e in range(n - 1):  # messages carry the node weights of the variable they leave
            fwd.append(logsumexp((logw + fwd[-1])[:, None] + pots[e], axis=0))
            bwd.append(logsumexp((logw + bwd[-1])[None, :] + pots[n - 2 - e], axis=1))
        bwd = bwd[::-1]
        for i in range(n):
            lm = logw + fwd[i] + bwd[i]
            m = np.exp(lm - lm.max())
            out[ci, i] = (m @ x) / m.sum()
    return out


def reference(family: str, data: dict, checkpoints) -> np.ndarray:
    return separable_reference(data, checkpoints) if family == "separable" else coupled_reference(data, checkpoints)


# ---------------------------------------------------------------------------- one belief along one data set
def track(belief, t_run: int, checkpoints, ref: np.ndarray, rng, sample_ok=lambda b: True) -> dict:
    """Update ``belief`` with observations 0..t_run-1; measure at every checkpoint <= t_run.

    Returns:
        ``{t: {"err", "update_s" (sum over the first t updates), "sample_s" (1000 draws or None)}}``
        plus, for polynomial beliefs, the degree, the smallest coefficient and the sampling path.
    """
    out, cum = {}, 0.0
    for t in range(t_run):
        start = time.perf_counter()
        belief = belief.update(0, 0, t)
        cum += time.perf_counter() - start
        if t + 1 not in checkpoints:
            continue
        row = {
            "err": float(np.max(np.abs(belief.mean() - ref[checkpoints.index(t + 1)]))),
            "update_s": cum,
            "sample_s": None,
        }
        if sample_ok(belief):
            start = time.perf_counter()
            belief.sample(rng, 1000)
            row["sample_s"] = time.perf_counter() - start
        if isinstance(belief, PolynomialBelief):
            row.update(
                degree=list(belief.degree),
                min_coeff=min(p.min_coeff() for _, p in belief.factors),
                coeffs=int(sum(p.coeffs.size for _, p in belief.factors)),
                sampling=belief.last_sampling_method,
            )
        out[t + 1] = row
    return out


def retime(runs: list[dict], make, t_run: int, checkpoints, refs: list, seeds, repeats: int, sample_ok=None) -> None:
    """Run each seed's track ``repeats - 1`` more times (``make(seed)`` builds a fresh, identically seeded
    belief) and keep, per seed and checkpoint, the smallest update and sample times.  The two CPU cores of
    the benchmark machine are shared: a burst of other work inflates one ~10 ms polynomial run several times
    over; the minimum of a few runs is the time the code itself takes.  Applied alike to every belief."""
    for _ in range(repeats - 1):
        for run, seed, ref in zip(runs, seeds, refs):
            again = track(
                make(seed), t_run, checkpoints, ref, np.random.default_rng(seed), sample_ok or (lambda b: True)
            )
            for t, row in again.items():
                for key in ("update_s", "sample_s"):
                    if row[key] is not None and run[t][key] is not None:
                        run[t][key] = min(run[t][key], row[key])


def _median(rows: list[dict], key: str):
    vals = [r[key] for r in rows if r.get(key) is not None]
    return float(np.median(vals)) if vals else None


# ---------------------------------------------------------------------------- polynomial
# MCMC on a signed dense tensor evaluates it at ~37k points (burn-in 500 x 64 chains): above this
# many coefficient-point products the sampling time is not measured (N = 6 capped: 1.8e11).
MCMC_WORK_LIMIT = 2e10


def polynomial_belief(
    family: str, n: int, data: dict, t_max: int, dense_limit: int, backend: str = "compiled"
) -> tuple[PolynomialBelief, dict]:
    """The exact belief for ``family`` and how it is configured (cap only where the size demands it)."""
    size = int(np.prod(degrees(family, n, data, t_max) + 1))
    capped = family == "coupled" and size > dense_limit
    # Elevation cannot make OLS-reduced coefficients non-negative within memory (they oscillate at
    # ~1e8 for N = 4), so a capped belief goes straight to MCMC instead of elevating to degree 103.
    from hybridsa.beliefs import SamplerSettings

    settings = SamplerSettings(max_elevation_steps=0) if capped else None
    b = PolynomialBelief(
        "box",
        n,
        groups=[(i,) for i in range(n)],
        likelihood=poly_likelihood(family, n, data),
        degree_cap=CAP if capped else None,
        reduce_method="ols",
        sampler_settings=settings,
        backend=backend,
    )
    return b, {
        "capped": capped,
        "dense_size_uncapped": size,
        "degree_cap": CAP if capped else None,
        "reduce_method": "ols" if capped else None,
    }


def poly_sample_ok(b: PolynomialBelief) -> bool:
    signed = [p for _, p in b.factors if p.min_coeff() < 0]
    return sum(p.coeffs.size for p in signed) * 37_000 <= MCMC_WORK_LIMIT


def run_polynomial(family, n, datas, refs, checkpoints, seeds, dense_limit, backend="compiled", repeats=1) -> dict:
    per_seed, info = [], None
    for seed in seeds:
        b, info = polynomial_belief(family, n, datas[seed], checkpoints[-1], dense_limit, backend)
        per_seed.append(track(b, checkpoints[-1], checkpoints, refs[seed], np.random.default_rng(seed), poly_sample_ok))
    if repeats > 1 and not info["capped"]:  # (capped runs cost ~1 s per update at N = 6)

        def make(seed):
            return polynomial_belief(family, n, datas[seed], checkpoints[-1], dense_limit, backend)[0]

        retime(per_seed, make, checkpoints[-1], checkpoints, [refs[s] for s in seeds], seeds, repeats, poly_sample_ok)
    out = {}
    for t in checkpoints:
        rows = [r[t] for r in per_seed]
        out[t] = {
            "err": _median(rows, "err"),
            "update_s": _median(rows, "update_s"),
            "sample_s": _median(rows, "sample_s"),
            "degree": rows[0]["degree"],
            "coeffs": rows[0]["coeffs"],
            "min_coeff": min(r["min_coeff"] for r in rows),
            "sampling": rows[0]["sampling"],
            "seeds": len(rows),
            "backend": backend,
            **info,
        }
    return out


def warm_up(backend: str) -> float:
    """Load (or compile) what the timed polynomial runs use: factored and merged updates, an OLS-capped
    dense group, moments, mixture draws.  Returns its wall time in seconds."""
    start = time.perf_counter()
    lik = FactoredPoly([((0, 1), BernsteinPoly.linear(0.1, [0.3, 0.4]))], 3)
    sep = FactoredPoly([((i,), BernsteinPoly([0.2, 0.7])) for i in range(3)], 3)
    b = PolynomialBelief("box", 3, groups=[(0,), (1,), (2,)], degree_cap=2, reduce_method="ols", backend=backend)
    for poly in (sep, sep, lik, lik, lik):
        b = b.condition(poly)
        b.mean()
    PolynomialBelief("box", 3, groups=[(0,), (1,), (2,)], backend=backend).condition(sep).sample(
        np.random.default_rng(0), 10
    )
    return time.perf_counter() - start


def backend_times(reps: int = 3, updates: int = 30) -> list[dict]:
    """Per-update time of both backends on a 2-D degree-12 group (benchmark cap): the product alone
    (degree 12 -> 13), and with the cap reducing every update by OLS or by the positive NNLS projection."""
    rng = np.random.default_rng(0)
    liks = []
    for i in range(12 + 1 + updates):
        lin = BernsteinPoly.linear(0.1, rng.uniform(0.1, 0.4, 2))
        liks.append(lin if i % 2 else 1.0 - lin)
    out = []
    for cap, method in ((None, None), (CAP, "ols"), (CAP, "positive")):
        row = {"case": "2-D degree 12, " + ("product only" if cap is None else f"cap {cap}, {method} reduction")}
        for backend in ("python", "compiled"):
            best = math.inf
            for _ in range(reps):
                b = PolynomialBelief("box", 2, degree_cap=cap, reduce_method=method or "ols", backend=backend)
                for poly in liks[:12]:
                    b = b.condition(poly)
                if cap is not None:
                    b = b.condition(liks[12])  # at the cap from here on: every update reduces
                start = time.perf_counter()
                for poly in liks[13:]:
                    nb = b.condition(poly)
                    b = b if cap is None else nb  # product only: always from the same degree-12 belief
                best = min(best, (time.perf_counter() - start) / updates)
            row[f"{backend}_us"] = 1e6 * best
        out.append(row)
    return out


# ---------------------------------------------------------------------------- particles
def particle_belief(kind: str, family: str, data: dict, m: int, seed: int, args):
    n = len(data["theta"])
    ent = int(np.random.SeedSequence([seed, FAMILIES.index(family), n, m]).generate_state(1)[0])
    lik = particle_likelihood(family, data)
    prior = lambda rng, k: rng.random((k, n))
    if kind == "WeightedParticles":
        return WeightedParticles(lik, prior_sampler=prior, num_particles=m, seed=ent)
    return ParticleFilter(
        lik,
        prior_sampler=prior,
        num_particles=m,
        seed=ent,
        jitter_var=args.pf_jitter,
        resample_threshold=args.pf_threshold,
    )


def search_particles(kind, family, n, datas, refs, checkpoints, targets, args) -> tuple[dict, list]:
    """Smallest M on the grid whose median error reaches ``targets[t]``, for every checkpoint t.

    Returns:
        ``({t: row}, curve)``: the row at M* (``reached`` False: the largest M run, ``budget``
        True when the search ran out of time), and every (M, t, median error) measured.
    """
    seeds, half = list(range(args.seeds)), args.seeds // 2 + 1
    result, curve, start = {}, [], time.perf_counter()
    last, runs_at = {}, {}
    for m in args.grid:
        open_t = [t for t in checkpoints if t not in result]
        if not open_t:
            break
        if time.perf_counter() - start > args.search_budget:
            for t in open_t:
                result[t] = {**last.get(t, {}), "reached": False, "budget": True}
            break
        t_run, runs = max(open_t), []
        for seed in seeds:
            runs.append(
                track(
                    particle_belief(kind, family, datas[seed], m, seed, args),
                    t_run,
                    checkpoints,
                    refs[seed],
                    np.random.default_rng(seed),
                )
            )
            # More than half the seeds miss every open target: the median cannot reach it at this M.
            if all(sum(r[t]["err"] > targets[t] for r in runs) >= half for t in open_t):
                break
        runs_at[m] = (runs, t_run)
        for t in open_t:
            rows = [r[t] for r in runs]
            row = {
                "M": m,
                "err": _median(rows, "err"),
                "update_s": _median(rows, "update_s"),
                "sample_s": _median(rows, "sample_s"),
                "seeds": len(rows),
                "target": targets[t],
            }
            curve.append({"M": m, "t": t, "err": row["err"], "update_s": row["update_s"], "seeds": len(rows)})
            last[t] = row
            if len(rows) == len(seeds) and row["err"] <= targets[t]:
                result[t] = {**row, "reached": True, "budget": False}
        print(
            f"  {family:9s} N={n} {kind:17s} M={m:>8d}: "
            + ", ".join(f"t={t} err={last[t]['err']:.4f}{'*' if t in result else ''}" for t in open_t),
            flush=True,
        )
    for t in checkpoints:
        if t not in result:
            result[t] = {**last[t], "reached": False, "budget": False}
    if args.repeats > 1:  # the reported rows' times: the per-seed minimum of repeated runs, as for the polynomial
        for m in sorted({row["M"] for row in result.values()}):
            runs, t_run = runs_at[m]
            if len(runs) != len(seeds):
                continue

            def make(seed, m=m):
                return particle_belief(kind, family, datas[seed], m, seed, args)

            retime(runs, make, t_run, checkpoints, [refs[s] for s in seeds], seeds, args.repeats)
            for t, row in result.items():
                if row["M"] == m and t <= t_run:
                    rows = [r[t] for r in runs]
                    row.update(update_s=_median(rows, "update_s"), sample_s=_median(rows, "sample_s"))
    return result, curve


# ---------------------------------------------------------------------------- reporting
KINDS = ("WeightedParticles", "ParticleFilter")


def _fmt(x, spec=".2g", none="-"):
    return none if x is None else format(x, spec)


def table(rows: list[dict]) -> str:
    py = any(r.get("polynomial_python") for r in rows)  # --backend both: the reference's time too
    head = (
        f"{'family':9s} {'N':>2s} {'t':>4s} | {'poly size':>9s} {'err':>8s} {'ms/upd':>8s} "
        + (f"{'py ms/upd':>9s} " if py else "")
        + f"{'sum s':>8s} {'smp1k ms':>8s} | "
        + " | ".join(f"{k[:2]}: {'M*':>8s} {'err':>7s} {'ms/upd':>8s} {'sum s':>8s} {'smp1k ms':>8s}" for k in KINDS)
    )
    lines = [head, "-" * len(head)]
    for r in rows:
        p = r["polynomial"]
        size = f"{p['coeffs']}{'c' if p['capped'] else ''}"
        q = r.get("polynomial_python")
        pcell = f"{_fmt(None if q is None else 1e3 * q['update_s'] / r['t'], '.3g'):>9s} " if py else ""
        cells = [
            (
                f"{r['family']:9s} {r['N']:>2d} {r['t']:>4d} | {size:>9s} {_fmt(p['err'], '.1e'):>8s} "
                f"{_fmt(1e3 * p['update_s'] / r['t'], '.3g'):>8s} {pcell}{_fmt(p['update_s'], '.3g'):>8s} "
                f"{_fmt(None if p['sample_s'] is None else 1e3 * p['sample_s'], '.3g', 'n/m'):>8s}"
            )
        ]
        for k in KINDS:
            q = r.get(k)
            if q is None:
                cells.append(f"{k[:2]}: {'-':>8s} {'':>7s} {'':>8s} {'':>8s} {'':>8s}")
                continue
            mstar = f"{q['M']}" if q["reached"] else f"{'b' if q.get('budget') else ''}>{q['M']}"
            cells.append(
                f"{k[:2]}: {mstar:>8s} {_fmt(q['err'], '.4f'):>7s} {_fmt(1e3 * q['update_s'] / r['t'], '.3g'):>8s} "
                f"{_fmt(q['update_s'], '.3g'):>8s} {_fmt(1e3 * q['sample_s'], '.3g'):>8s}"
            )
        lines.append(" | ".join(cells))
    return "\n".join(lines)


def speedup(rows: list[dict], n: int = 3, t: int = 50, key: str = "polynomial") -> tuple[float, str]:
    """Particle time / polynomial time (``rows[...][key]``, the primary backend by default) at equal error."""
    r = next((r for r in rows if r["family"] == "separable" and r["N"] == n and r["t"] == t), None)
    if r is None or not r.get(key):
        return math.nan, f"separable N={n}, t={t} not measured"
    cands = [(r[k]["update_s"], k, r[k]) for k in KINDS if r.get(k)]
    reached = [c for c in cands if c[2]["reached"]]
    if reached:
        best = min(reached)
        return best[0] / r[key]["update_s"], f"{best[1]} at M={best[2]['M']} reaches err<={best[2]['target']:.3g}"
    best = max(cands)  # neither reached: the time at the largest M run, a lower bound on the ratio
    return (
        best[0] / r[key]["update_s"],
        f"lower bound: no particle belief reached the target; {best[1]} at M={best[2]['M']}",
    )


def write_json(path: str, payload: dict) -> None:
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(os.path.abspath(path)), suffix=".tmp")
    with os.fdopen(fd, "w") as f:
        json.dump(payload, f, indent=1)
    os.replace(tmp, path)  # atomic: a reader sees the old file or the new one, never half


def plot(rows: list[dict], checkpoints, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(12, 9))
    styles = {"polynomial": "-", "WeightedParticles": "--", "ParticleFilter": ":"}
    colors = dict(zip(checkpoints, ["tab:blue", "tab:orange", "tab:red", "tab:green"]))
    for ax, fam in zip(axes[0], FAMILIES):
        for t in checkpoints:
            sub = sorted((r for r in rows if r["family"] == fam and r["t"] == t), key=lambda r: r["N"])
            for key in ("polynomial",) + KINDS:
                pts = [(r["N"], r[key]["update_s"], r[key].get("reached", True)) for r in sub if r.get(key)]
                if not pts:
                    continue
                ax.plot([p[0] for p in pts], [p[1] for p in pts], styles[key], color=colors[t], label=f"{key}, t={t}")
                miss = [p for p in pts if not p[2]]
                ax.plot([p[0] for p in miss], [p[1] for p in miss], "x", color=colors[t], ms=9)
        ax.set(
            yscale="log",
            xlabel="N (latent parameters)",
            ylabel="update time summed over t [s]",
            title=f"{fam}: time at equal error (x: particle target not reached)",
        )
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=6, ncol=2)
    ax = axes[1, 0]
    for fam, mk in zip(FAMILIES, "os"):
        for key in KINDS:
            for t in checkpoints:
                sub = sorted(
                    (r for r in rows if r["family"] == fam and r["t"] == t and r.get(key)), key=lambda r: r["N"]
                )
                if sub:
                    ax.plot(
                        [r["N"] for r in sub],
                        [r[key]["M"] for r in sub],
                        styles[key],
                        marker=mk,
                        color=colors[t],
                        label=f"{fam} {key[:2]} t={t}",
                    )
    ax.set(yscale="log", xlabel="N", ylabel="M* (smallest M reaching the target)", title="particles needed")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=6, ncol=2)
    ax = axes[1, 1]
    for fam, mk in zip(FAMILIES, "os"):
        for t in checkpoints:
            sub = sorted((r for r in rows if r["family"] == fam and r["t"] == t), key=lambda r: r["N"])
            ax.plot(
                [r["N"] for r in sub],
                [max(r["polynomial"]["err"], 1e-17) for r in sub],
                "-",
                marker=mk,
                color=colors[t],
                label=f"{fam} t={t}",
            )
    ax.set(
        yscale="log",
        xlabel="N",
        ylabel="polynomial posterior-mean error (max over dims)",
        title="polynomial error vs reference (coupled N>=4: degree cap 12, OLS)",
    )
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# ---------------------------------------------------------------------------- main
def parse(argv=None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="N=1..4, t=10,50, 5 seeds, M<=1e5 (about 2 minutes)")
    ap.add_argument("--n", type=int, nargs="+", help="numbers of latent parameters (default 1..6)")
    ap.add_argument("--t", type=int, nargs="+", help="observation counts (default 10 50 200)")
    ap.add_argument("--families", nargs="+", choices=FAMILIES, default=list(FAMILIES))
    ap.add_argument("--seeds", type=int, help="seeds per configuration (default 20)")
    ap.add_argument("--poly-dense-seeds", type=int, help="seeds for the capped dense polynomial runs (default 1)")
    ap.add_argument("--m-max", type=float, help="largest particle count (default 1e6)")
    ap.add_argument("--m-per-decade", type=int, help="grid points per decade from M=100 (default 2)")
    ap.add_argument(
        "--dense-limit",
        type=int,
        default=2_100_000,
        help="largest uncapped dense Bernstein tensor (coefficients) before the degree cap",
    )
    ap.add_argument("--pf-jitter", type=float, default=1e-4, help="ParticleFilter jitter variance")
    ap.add_argument("--pf-threshold", type=float, default=0.5, help="ParticleFilter resampling ESS fraction")
    ap.add_argument(
        "--search-budget", type=float, help="seconds per particle M search before its next M starts (default 120)"
    )
    ap.add_argument(
        "--backend",
        choices=("compiled", "python", "both"),
        default="both",
        help="PolynomialBelief backend of the rows; 'both' (default): compiled, with the python backend timed too",
    )
    ap.add_argument(
        "--timing-repeats",
        dest="repeats",
        type=int,
        help="runs per seed whose smallest update/sample time is reported, for every belief (default 3 with "
        "--quick, else 1; the particle search itself times once)",
    )
    ap.add_argument("--out", help="results JSON (default benchmarks/results/belief_scaling[_quick].json)")
    ap.add_argument("--png", help="figure path (default: --out with .png)")
    ap.add_argument("--report", metavar="JSON", help="only re-print the table and redraw the figure of a results file")
    args = ap.parse_args(argv)
    q = args.quick
    defaults = {
        "n": [1, 2, 3, 4] if q else [1, 2, 3, 4, 5, 6],
        "t": [10, 50] if q else [10, 50, 200],
        "seeds": 5 if q else 20,
        "poly_dense_seeds": 1,
        "m_max": 1e5 if q else 1e6,
        "m_per_decade": 1 if q else 2,
        "search_budget": 12.0 if q else 120.0,
        "repeats": 3 if q else 1,
    }
    for k, v in defaults.items():
        if getattr(args, k) is None:
            setattr(args, k, v)
    args.t = sorted(set(args.t))
    steps = round(math.log10(args.m_max / 100) * args.m_per_decade)
    args.grid = [round(100 * 10 ** (i / args.m_per_decade)) for i in range(steps + 1)]
    args.out = args.out or f"benchmarks/results/belief_scaling{'_quick' if q else ''}.json"
    args.png = args.png or os.path.splitext(args.out)[0] + ".png"
    return args


def main(argv=None) -> dict:
    args = parse(argv)
    if args.report:
        with open(args.report) as f:
            payload = json.load(f)
        plot(payload["rows"], payload["config"]["t"], os.path.splitext(args.report)[0] + ".png")
        print(table(payload["rows"]))
        if payload.get("speedup_at_N3_python") is not None:
            print(f"speedup_at_N3_python={payload['speedup_at_N3_python']:.4g}")
        print(f"speedup_at_N3={payload['speedup_at_N3']:.4g}")
        return payload
    cps, t_max, rows, curves = args.t, args.t[-1], [], []
    wall = time.perf_counter()
    print(f"# belief_scaling: N={args.n} t={cps} seeds={args.seeds} M grid={args.grid}", flush=True)
    primary = "python" if args.backend == "python" else "compiled"
    backends = [primary] + (["python"] if args.backend == "both" else [])
    warm = {b: warm_up(b) for b in backends}
    print("# warm-up (kernel load or compile) before timing: " + ", ".join(f"{b} {s:.2f}s" for b, s in warm.items()))
    for fam in args.families:
        for n in args.n:
            seeds = list(range(args.seeds))
            datas = {s: simulate(fam, n, s, t_max) for s in seeds}
            start = time.perf_counter()
            refs = {s: reference(fam, datas[s], cps) for s in seeds}
            ref_s = time.perf_counter() - start
            size = int(np.prod(degrees(fam, n, datas[0], t_max) + 1))
            poly_seeds = seeds[: args.poly_dense_seeds] if fam == "coupled" and size > args.dense_limit else seeds
            poly = run_polynomial(fam, n, datas, refs, cps, poly_seeds, args.dense_limit, primary, args.repeats)
            ref_poly = None
            if args.backend == "both":
                ref_poly = run_polynomial(
                    fam, n, datas, refs, cps, poly_seeds, args.dense_limit, "python", args.repeats
                )
                print(
                    f"{fam} N={n}: python backend "
                    + ", ".join(f"t={t}: {ref_poly[t]['err']:.1e} ({ref_poly[t]['update_s']:.3g}s)" for t in cps),
                    flush=True,
                )
            targets = {t: max(poly[t]["err"], 0.01) for t in cps}
            print(
                f"{fam} N={n}: reference {ref_s:.2f}s, polynomial err "
                + ", ".join(f"t={t}: {poly[t]['err']:.1e} ({poly[t]['update_s']:.3g}s)" for t in cps),
                flush=True,
            )
            part = {}
            for kind in KINDS:
                part[kind], curve = search_particles(kind, fam, n, datas, refs, cps, targets, args)
                curves += [{"family": fam, "N": n, "kind": kind, **c} for c in curve]
            for t in cps:
                rows.append(
                    {
                        "family": fam,
                        "N": n,
                        "t": t,
                        "target": targets[t],
                        "polynomial": poly[t],
                        **({"polynomial_python": ref_poly[t]} if ref_poly else {}),
                        **{k: part[k][t] for k in KINDS},
                    }
                )
    ratio, note = speedup(rows)
    ratio_py = speedup(rows, key="polynomial_python")[0] if args.backend == "both" else None
    btimes = backend_times() if args.backend == "both" else []
    payload = {
        "config": {k: v for k, v in vars(args).items()},
        "rows": rows,
        "curves": curves,
        "speedup_at_N3": ratio,
        "speedup_note": note,
        "speedup_at_N3_python": ratio_py,
        "warm_up_s": warm,
        "backend_times": btimes,
        "wall_s": time.perf_counter() - wall,
        "reference": {
            "separable": "exact rational arithmetic (Python integers / Fractions)",
            "coupled": "chain sum-product on Gauss-Legendre nodes, exact for the polynomial "
            "posterior; float64 log-domain (~1e-13)",
        },
    }
    write_json(args.out, payload)
    plot(rows, cps, args.png)
    print()
    print(table(rows))
    print(
        f"\n(poly size: Bernstein coefficients, 'c' = degree cap {CAP} with OLS; 'n/m': sampling not measured; "
        f"M* '>M': target not reached up to M ('b>M': search time budget hit first); particle target = max(polynomial error, 0.01); "
        f"wall {payload['wall_s']:.0f}s; {note})"
    )
    if btimes:
        print("\nper-update time by PolynomialBelief backend (best of 3 runs of 30 updates):")
        for r in btimes:
            print(
                f"  {r['case']:42s} python {r['python_us']:9.1f} us  compiled {r['compiled_us']:9.1f} us  "
                f"({r['python_us'] / r['compiled_us']:.1f}x)"
            )
        sep = next((r for r in rows if r["family"] == "separable" and r["N"] == 3 and r["t"] == cps[-1]), None)
        if sep is not None:
            c, p = (1e6 * sep[k]["update_s"] / sep["t"] for k in ("polynomial", "polynomial_python"))
            case = f"separable N=3, t={sep['t']} (median of seeds)"
            print(f"  {case:42s} python {p:9.1f} us  compiled {c:9.1f} us  ({p / c:.1f}x)")
    print(f"wrote {args.out} and {args.png}")
    if ratio_py is not None:
        print(f"speedup_at_N3_python={ratio_py:.4g}")
    print(f"speedup_at_N3={ratio:.4g}")
    return payload


if __name__ == "__main__":
    sys.exit(0 if main() else 1)
