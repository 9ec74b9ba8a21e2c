"""How peaked the likelihood is on the Ch.5 fields: the posterior over θ along real episodes, exact vs particles.

The seed explains the particle methods' SeaGrid failures (BAMCP-G failing 85-100 % of runs) by
transitions so sensitive to θ that "a slight deviation from the true parameter values would result in
significantly different transition probabilities", so that BAMCP-G, whose samples are fixed, depends on
"the existence of a sample similar to the underlying MDP".  This benchmark measures that mechanism
directly, without any search: for each field and seeded episode it

1. draws the true θ from the prior exactly as the episode runner does (seed ``s``: the stream
   ``default_rng([s, 0])``, :func:`hybridsa.runs.episodes.run_episode`), so seed ``s`` is the θ of
   episode ``s`` of every Ch.5 experiment;
2. drives the episode with a fixed policy that needs no belief (``--policy``, default both, each its own
   set of rows): ``clairvoyant`` (the optimal time-indexed policy of the known-θ MDP at the true θ, what
   a perfect learner would do) and ``prior_mean`` (the θ-blind policy optimal at the prior-mean θ, whose
   runs are longer and time out more often: more observations);
3. updates in lock-step, on every real transition the runner would update on (not the one that ends
   the episode):

   * ``ref``: the true posterior on a ``--grid`` × ``--grid`` cell-centred grid over [0, 1]² (log
     likelihoods summed, no degree cap): the reference;
   * ``exact``: the problem's exact polynomial belief (``model.exact_belief()``, with the domain's
     degree cap: 12 on SeaGrid as in the seed, none on Grid5);
   * ``g{M}``: BAMCP-G (``WeightedParticles``) and ``pf{M}``: BAMCP-PF (``ParticleFilter``), built
     from ``conf/planner/bamcp_g_thesis.yaml`` / ``bamcp_pf_thesis.yaml`` (no reinvigoration; PF
     resamples every update with jitter N(0, 0.01) read as a variance) through
     :func:`hybridsa.runs.build_planner.planner_belief` with the runner's belief seed ``7919 s + 2``.

Columns of the per-step CSV (one row per seed, field and step ``t`` = updates so far; θ axes 0, 1 are
(θ_h, θ_v) on SeaGrid and (θ1, θ2) on Grid5):

* ``seed, field, policy, t, s, a, s2`` (the transition that led to row t; empty at t = 0),
  ``theta_0, theta_1`` (true θ), ``done`` (1 on the episode's last row), ``failed`` (that episode failed);
* ``ref_var_0, ref_var_1, ref_var`` (per component and summed), ``ref_err`` (‖posterior mean − θ‖),
  ``ref_area``: the effective area ``(Σ p)² / Σ p²`` of the true posterior (in units of [0, 1]²).  For
  M prior draws reweighted by the likelihood, ``ESS / M → ref_area``: ``M · ref_area`` is BAMCP-G's
  expected ESS, and below 1 a fixed prior sample holds, on average, no particle where the posterior is;
* ``exact_var_0, exact_var_1, exact_var, exact_err``, ``exact_tv`` (total variation from ``ref`` on the
  grid), ``exact_degree`` (largest per-variable degree of the exact belief);
* per M: ``g{M}_ess`` (ESS after weighting; G never resamples), ``g{M}_nearest`` (distance from the true
  θ to its nearest particle: constant, the samples are fixed), ``g{M}_top`` (distance from the true θ to
  the heaviest particle), ``g{M}_err`` (weighted-mean error), ``g{M}_depr`` (deprivations so far:
  updates where every particle had likelihood 0, skipped), ``g{M}_near_tv`` and ``g{M}_top_tv``: the
  total variation between the observed row ``T(s, a, ·)`` at the true θ and at the nearest (heaviest)
  particle, i.e. how different "the sample most similar to the underlying MDP" is where the glider is;
* per M: ``pf{M}_ess`` (ESS of this update's weights *before* resampling, computed from the filter's own
  likelihood at its particles; the filter resamples to uniform weights after every update, so its ESS
  after resampling is always M), ``pf{M}_nearest`` (after resampling and jitter), ``pf{M}_err``,
  ``pf{M}_depr``, ``pf{M}_near_tv``.

Written: ``benchmarks/results/ch5_likelihood_sharpness.csv.gz`` (the rows) and
``ch5_likelihood_sharpness.json`` (per policy and field: medians and quartiles at t = 0, 5, 10, 20, 40
and at each episode's end, collapse times, per-episode means; commit, load average, date, run time per
field), and the Markdown tables ``ch5_likelihood_sharpness.md``.

    python benchmarks/chapters/ch5_likelihood_sharpness.py [--episodes 100] [--fields ...] [--policy clairvoyant prior_mean]
    python benchmarks/chapters/ch5_likelihood_sharpness.py --quick     # seconds: 2 episodes, 6 steps, coarse grid
"""

from __future__ import annotations

import argparse
import csv
import datetime
import gzip
import io
import json
import math
import os
import subprocess
import time
from pathlib import Path

import numpy as np
from hydra.utils import instantiate
from omegaconf import OmegaConf
from scipy.special import gammaln, xlog1py, xlogy

from hybridsa.beliefs.bernstein import BernsteinPoly, FactoredPoly
from hybridsa.experiments.repo import BENCHMARK_RESULTS, CONF_DIR, REPO_ROOT
from hybridsa.experiments.results import atomic_write_text
from hybridsa.planners.baselines.theta_baselines import optimal_table, prior_mean_theta
from hybridsa.runs.build_planner import planner_belief
from hybridsa.types import make_rngs

ROOT = REPO_ROOT
CONF = CONF_DIR
OUT = BENCHMARK_RESULTS
STEM = "ch5_likelihood_sharpness"
#: the Ch.5 fields where θ matters (conf/domain/<name>.yaml), in table order
FIELDS = ("seagrid_strait", "grid5_hard", "seagrid_ripple")
SUMMARY_TS = (0, 5, 10, 20, 40)
POLICIES = ("clairvoyant", "prior_mean")
#: an ESS at or below this counts as collapsed (a handful of particles carry the belief)
ESS_COLLAPSED = 5.0


# --------------------------------------------------------------------------- configuration
def domain_problem(name: str):
    """The Problem of ``conf/domain/<name>.yaml`` (its ``factory`` block, as the experiments build it)."""
    return instantiate(OmegaConf.load(CONF / "domain" / f"{name}.yaml").factory)


def planner_belief_block(name: str) -> dict | None:
    """The ``belief`` block of ``conf/planner/<name>.yaml`` with its ``defaults`` chain merged (parents first).

    Returns:
        the merged mapping (``_target_``, ``kind``, ``num_particles``, ...), or None for the exact prior.
    """
    cfg = OmegaConf.to_container(OmegaConf.load(CONF / "planner" / f"{name}.yaml"))
    merged: dict | None = None
    for parent in cfg.get("defaults", []):
        if isinstance(parent, str) and parent != "_self_" and (CONF / "planner" / f"{parent}.yaml").exists():
            block = planner_belief_block(parent)
            if block is not None:
                merged = {**(merged or {}), **block}
    # A child's ``belief: null`` is read as "nothing to add" (only the root hp2.yaml has one), not as
    # Hydra's reset to the exact prior: no particle config in conf/planner resets its parent's belief.
    own = cfg.get("belief")
    return merged if own is None else {**(merged or {}), **own}


def particle_configs(ms) -> list[tuple[str, dict]]:
    """``[(column prefix, planner config with a belief block)]``: BAMCP-G then BAMCP-PF, each at every M."""
    out = []
    for prefix, name in (("g", "bamcp_g_thesis"), ("pf", "bamcp_pf_thesis")):
        block = planner_belief_block(name)
        for m in ms:
            out.append((f"{prefix}{m}", {"name": f"{name}_M{m}", "belief": {**block, "num_particles": int(m)}}))
    return out


# --------------------------------------------------------------------------- the reference grid
def _basis(n: int, t: np.ndarray) -> np.ndarray:
    """Bernstein basis ``B_{k,n}(t)``, shape (len(t), n + 1) (log space: stable at any n)."""
    k = np.arange(n + 1)
    lc = gammaln(n + 1) - gammaln(k + 1) - gammaln(n - k + 1)
    return np.exp(lc[None, :] + xlogy(k[None, :], t[:, None]) + xlog1py((n - k)[None, :], -t[:, None]))


class Grid:
    """Cell centres ``t_i = (i + 1/2) / G`` on each axis of [0, 1]² and box polynomials evaluated on them.

    Args:
        size: G, cells per axis (spacing 1/G; a posterior standard deviation below ~1/G is not resolved).
    """

    def __init__(self, size: int):
        self.size = int(size)
        self.t = (np.arange(self.size) + 0.5) / self.size
        self._bases: dict[int, np.ndarray] = {}

    def basis(self, n: int) -> np.ndarray:
        if n not in self._bases:
            self._bases[n] = _basis(n, self.t)
        return self._bases[n]

    def values(self, poly) -> np.ndarray:
        """A box polynomial in 2 variables on the grid, shape (G, G) (axis 0: θ_0, axis 1: θ_1).

        A FactoredPoly is evaluated factor by factor on its own axis (outer product); a dense one as
        ``B_0 C B_1ᵀ``, which is exact and costs two small matrix products instead of G² evaluations.
        """
        if isinstance(poly, FactoredPoly):
            out = np.ones((self.size, self.size))
            for vars_, p in poly.factors:
                out = out * self._on_vars(vars_, p)
            return out
        if not isinstance(poly, BernsteinPoly) or poly.domain != "box" or poly.dim != 2:
            raise ValueError(f"the reference grid takes 2-D box polynomials, got {poly!r}")
        return self._on_vars((0, 1), poly)

    def _on_vars(self, vars_, p: BernsteinPoly) -> np.ndarray:
        c = np.asarray(p.coeffs, dtype=float)
        if len(vars_) == 2:
            b0, b1 = self.basis(c.shape[0] - 1), self.basis(c.shape[1] - 1)
            v = b0 @ c @ b1.T
            return v if tuple(vars_) == (0, 1) else v.T
        vals = self.basis(c.shape[0] - 1) @ c
        return vals[:, None] if vars_[0] == 0 else vals[None, :]

    def belief_values(self, belief) -> np.ndarray:
        """An exact (polynomial) belief's density on the grid, shape (G, G)."""
        out = np.ones((self.size, self.size))
        for vars_, p in belief.factors:
            out = out * self._on_vars(vars_, p)
        return out


def _grid_stats(logp: np.ndarray, grid: Grid, theta: np.ndarray) -> tuple[dict, np.ndarray]:
    """Moments of the grid posterior ``exp(logp)`` (G, G): (columns, normalised cell masses (G, G))."""
    p = np.exp(logp - logp.max())
    p /= p.sum()
    t = grid.t
    m0, m1 = p.sum(axis=1), p.sum(axis=0)
    mu = np.array([m0 @ t, m1 @ t])
    var = np.array([m0 @ (t - mu[0]) ** 2, m1 @ (t - mu[1]) ** 2])
    cols = {
        "ref_var_0": var[0],
        "ref_var_1": var[1],
        "ref_var": var.sum(),
        "ref_err": float(np.linalg.norm(mu - theta)),
        "ref_area": float(1.0 / np.sum(p * p) / grid.size**2),
    }
    return cols, p


# --------------------------------------------------------------------------- one episode
def _policy_table(problem, theta, policy: str) -> np.ndarray:
    """(H, S) time-indexed actions: optimal at the true θ (clairvoyant) or at the prior mean (θ-blind)."""
    if policy == "clairvoyant":
        return optimal_table(problem.model, theta, problem.max_steps)
    if policy == "prior_mean":
        return optimal_table(problem.model, prior_mean_theta(problem), problem.max_steps)
    raise ValueError(f"policy must be 'clairvoyant' or 'prior_mean', got {policy!r}")


def row_tv(model, s: int, a: int, theta, other) -> float:
    """Total variation between ``T(s, a, ·)`` at ``theta`` and at ``other`` (each shape (N,)), in [0, 1]."""
    p, q = model.outcome_probs(s, a, list(theta)), model.outcome_probs(s, a, list(other))
    return 0.5 * sum(abs(p[k] - q.get(k, 0.0)) for k in p)


def _particle_cols(prefix: str, b, theta: np.ndarray, ess: float, model=None, sa=None) -> dict:
    """The columns of one particle belief ``b`` after an update (``sa``: the observed (s, a), or None at t = 0)."""
    x, w = b.particles, b.weights
    d = np.linalg.norm(x - theta[None, :], axis=1)
    near, top = int(np.argmin(d)), int(np.argmax(w))
    cols = {f"{prefix}_ess": float(ess), f"{prefix}_nearest": float(d[near])}
    if prefix.startswith("g"):
        cols[f"{prefix}_top"] = float(d[top])
    cols[f"{prefix}_err"] = float(np.linalg.norm(w @ x - theta))
    cols[f"{prefix}_depr"] = int(b.deprivations)
    tv = (lambda i: row_tv(model, sa[0], sa[1], theta, x[i])) if sa is not None else (lambda i: None)
    cols[f"{prefix}_near_tv"] = tv(near)
    if prefix.startswith("g"):
        cols[f"{prefix}_top_tv"] = tv(top)
    return cols


def episode_rows(
    problem, field: str, seed: int, ms=(100, 500), grid: Grid | None = None, policy: str = "clairvoyant", max_steps=None
) -> list[dict]:
    """One seeded episode driven by ``policy``, with every belief updated in lock-step.

    Args:
        problem: a Problem with an HP²-MDP model over θ ∈ [0, 1]² (box).
        field: the name written in the ``field`` column.
        seed: the episode seed (the runner's: true θ from ``default_rng([seed, 0])``).
        ms: particle counts M for BAMCP-G and BAMCP-PF.
        grid: the reference grid (default 512 cells per axis).
        max_steps: stop after this many real steps (default the problem's step limit).

    Returns:
        one dict per step t = 0 .. (updates made), the columns of the module docstring.
    """
    model = problem.model
    if model.domain != "box" or model.dim != 2:
        raise ValueError(f"{field}: the sharpness benchmark needs θ on [0, 1]², got {model.domain}/{model.dim}")
    grid = grid or Grid(512)
    world_np, world_rng = make_rngs(np.random.default_rng([seed, 0]))
    s, x = problem.initial_state, problem.sample_hidden(world_np)
    theta = np.asarray(x, dtype=float)
    table = _policy_table(problem, theta, policy)
    H = int(problem.max_steps if max_steps is None else min(max_steps, problem.max_steps))
    exact = problem.prior
    with np.errstate(divide="ignore"):
        logp = np.log(np.maximum(grid.belief_values(exact), 0.0))
    parts = {}
    for prefix, pcfg in particle_configs(ms):
        parts[prefix] = planner_belief(pcfg, problem, seed=seed * 7919 + 2)
    base = {"seed": seed, "field": field, "policy": policy, "theta_0": theta[0], "theta_1": theta[1]}

    def row(t, tr, ess_pf):
        sa = None if tr[0] == "" else (tr[0], tr[1])
        ref, p = _grid_stats(logp, grid, theta)
        q = np.maximum(grid.belief_values(exact), 0.0)
        q /= q.sum()
        ev, em = exact.var(), exact.mean()
        r = {**base, "t": t, "s": tr[0], "a": tr[1], "s2": tr[2], **ref}
        r.update(
            exact_var_0=ev[0],
            exact_var_1=ev[1],
            exact_var=float(ev.sum()),
            exact_err=float(np.linalg.norm(em - theta)),
            exact_tv=float(0.5 * np.abs(p - q).sum()),
            exact_degree=int(max(exact.degree)),
        )
        for prefix, b in parts.items():
            ess = b.ess if prefix.startswith("g") else ess_pf[prefix]
            r.update(_particle_cols(prefix, b, theta, ess, model, sa))
        return r

    rows = [row(0, ("", "", ""), {k: float(b.num_particles) for k, b in parts.items()})]
    steps, done = 0, False
    env = problem.env
    while steps < H and not done:
        a = int(table[table.shape[0] - 1 - steps, s])
        s2, x, _, done, o = env.step(s, x, a, world_rng)
        steps += 1
        if not done:  # the runner does not update on the transition that ends the episode
            with np.errstate(divide="ignore"):
                logp = logp + np.log(np.maximum(grid.values(model.likelihood(s, a, s2, o)), 0.0))
            exact = exact.update(s, a, s2, o)
            ess_pf = {}
            for prefix, b in parts.items():
                if prefix.startswith("pf"):
                    # The filter's weights before resampling: its (uniform) weights times its own likelihood.
                    w = b.weights * b.likelihood(s, a, s2, o, b.particles)
                    ess_pf[prefix] = float(w.sum() ** 2 / np.sum(w * w)) if w.sum() > 0 else 0.0
                parts[prefix] = b.update(s, a, s2, o)
            rows.append(row(len(rows), (s, a, s2), ess_pf))
        s = s2
    failed = (not done and problem.timeout_is_failure and steps >= problem.max_steps) or (
        done and s in problem.info.get("failure_states", ())
    )
    for r in rows:
        r["failed"] = int(failed)
        r["done"] = 0
    rows[-1]["done"] = 1
    return rows


# --------------------------------------------------------------------------- summaries
def _quartiles(v) -> dict:
    v = np.asarray([x for x in v if x is not None], dtype=float)
    if not len(v):
        return {"n": 0}
    q25, q50, q75 = np.percentile(v, [25, 50, 75])
    return {"n": int(len(v)), "median": float(q50), "q25": float(q25), "q75": float(q75)}


def summary_columns(ms) -> list[str]:
    cols = ["ref_var", "ref_var_0", "ref_var_1", "ref_area", "ref_err"]
    cols += ["exact_var", "exact_var_0", "exact_var_1", "exact_err", "exact_tv", "exact_degree"]
    for m in ms:
        cols += [f"g{m}_ess", f"g{m}_nearest", f"g{m}_top", f"g{m}_err", f"g{m}_depr", f"g{m}_near_tv", f"g{m}_top_tv"]
    for m in ms:
        cols += [f"pf{m}_ess", f"pf{m}_nearest", f"pf{m}_err", f"pf{m}_depr", f"pf{m}_near_tv"]
    return cols


def tv_columns(ms) -> list[str]:
    return [f"g{m}_near_tv" for m in ms] + [f"g{m}_top_tv" for m in ms] + [f"pf{m}_near_tv" for m in ms]


def _first_t(rows: list[dict], cond) -> float:
    for r in rows:
        if cond(r):
            return float(r["t"])
    return math.inf


def summarise(rows_by_seed: dict[int, list[dict]], ms) -> dict:
    """Medians and quartiles over episodes at t in :data:`SUMMARY_TS` (episodes still running) and at the end.

    Also per episode, censored at its end (``inf`` if never): the first t where BAMCP-G's (BAMCP-PF's
    before resampling) ESS is <= :data:`ESS_COLLAPSED`, and the first t where ``M · ref_area < 1``: a set
    of M prior draws holds, in expectation, less than one particle in the true posterior's effective
    area (the posterior is narrower than the particle set's spacing).  A criterion on the posterior's
    standard deviation would miss that: on ``seagrid_ripple`` the posterior is narrow but multimodal.
    """
    cols = summary_columns(ms)
    out: dict = {"at": {}, "collapse": {}, "episode_mean": {}}
    eps = list(rows_by_seed.values())
    for t in SUMMARY_TS:
        alive = [rs[t] for rs in eps if len(rs) > t]
        out["at"][str(t)] = {c: _quartiles([r[c] for r in alive]) for c in cols}
    out["at"]["end"] = {c: _quartiles([rs[-1][c] for rs in eps]) for c in cols}
    out["at"]["end"]["t"] = _quartiles([rs[-1]["t"] for rs in eps])
    for m in ms:
        for name, cond in (
            (f"g{m}_ess_collapsed", lambda r, m=m: r[f"g{m}_ess"] <= ESS_COLLAPSED),
            (f"g{m}_M_area_below_1", lambda r, m=m: m * r["ref_area"] < 1.0),
            (f"pf{m}_ess_collapsed", lambda r, m=m: r[f"pf{m}_ess"] <= ESS_COLLAPSED),
        ):
            ts = [_first_t(rs, cond) for rs in eps]
            fin = [v for v in ts if math.isfinite(v)]
            med = float(np.median(ts))
            out["collapse"][name] = {
                "episodes": len(ts),
                "happened": len(fin),
                "median_t": med if math.isfinite(med) else None,
                "q25_t": float(np.percentile(fin, 25)) if fin else None,
                "q75_t": float(np.percentile(fin, 75)) if fin else None,
            }
    # Per episode, the mean over its updates of each row-TV column (how far the particle's MDP is from the
    # true one where the glider actually went), then quartiles over episodes.
    out["episode_mean"] = {
        c: _quartiles([np.mean([r[c] for r in rs[1:]]) if len(rs) > 1 else None for rs in eps]) for c in tv_columns(ms)
    }
    out["failed"] = int(sum(rs[-1]["failed"] for rs in eps))
    return out


def _fmt(q: dict, digits: str = ".3g") -> str:
    if not q.get("n"):
        return "—"
    return f"{q['median']:{digits}} [{q['q25']:{digits}}, {q['q75']:{digits}}]"


def markdown(summary: dict, ms) -> str:
    """The per-field tables of the docs: median [quartiles] over episodes at each t."""
    m_lo, m_hi = min(ms), max(ms)
    lines = []
    for fs in summary["results"]:
        field = fs["field"]
        title = (
            f"#### `{field}`, {fs['policy']} policy ({fs['episodes']} episodes, {fs['summary']['failed']} failed; "
            f"updates per episode {_fmt(fs['summary']['at']['end']['t'], '.0f')})"
        )
        head = (
            f"| t | episodes | true posterior var (θ_0 + θ_1) | M·area, M = {m_hi} | exact (capped) var | exact TV "
            f"| G-{m_lo} ESS | G-{m_hi} ESS | G-{m_hi} nearest | G-{m_hi} heaviest | PF-{m_lo} ESS | PF-{m_hi} ESS "
            f"| PF-{m_hi} nearest | deprivations G-{m_hi} / PF-{m_hi} |"
        )
        lines += [title, "", head, "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for t in [*map(str, SUMMARY_TS), "end"]:
            a = fs["summary"]["at"][t]
            n = a["ref_var"].get("n", 0)
            if not n:
                continue
            area = a["ref_area"]
            m_area = {k: (v * m_hi if k in ("median", "q25", "q75") else v) for k, v in area.items()}
            lines.append(
                f"| {t} | {n} | {_fmt(a['ref_var'])} | {_fmt(m_area)} | {_fmt(a['exact_var'])} | {_fmt(a['exact_tv'], '.2f')} "
                f"| {_fmt(a[f'g{m_lo}_ess'])} | {_fmt(a[f'g{m_hi}_ess'])} | {_fmt(a[f'g{m_hi}_nearest'], '.3f')} "
                f"| {_fmt(a[f'g{m_hi}_top'], '.3f')} | {_fmt(a[f'pf{m_lo}_ess'])} | {_fmt(a[f'pf{m_hi}_ess'])} "
                f"| {_fmt(a[f'pf{m_hi}_nearest'], '.3f')} | {_fmt(a[f'g{m_hi}_depr'], '.0f')} / "
                f"{_fmt(a[f'pf{m_hi}_depr'], '.0f')} |"
            )
        tvs = fs["summary"]["episode_mean"]
        lines += [
            "",
            "Row TV between the true MDP and a particle's where the glider went (episode mean; median [quartiles]): "
            + ", ".join(f"`{k}` {_fmt(v, '.3f')}" for k, v in tvs.items()),
        ]
        c = fs["summary"]["collapse"]
        lines += [
            "",
            "First step t where (median over episodes [quartiles of those where it happened]; never = censored):",
            "",
        ]
        for name, v in c.items():
            med = "never (median)" if v["median_t"] is None else f"{v['median_t']:.0f}"
            iq = "" if v["q25_t"] is None else f" [{v['q25_t']:.0f}, {v['q75_t']:.0f}]"
            lines.append(f"* `{name}`: {med}{iq}, in {v['happened']}/{v['episodes']} episodes")
        lines.append("")
    return "\n".join(lines)


def _commit() -> str:
    try:
        return subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True, check=True
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def _dirty() -> bool:
    try:
        out = subprocess.run(["git", "status", "--porcelain"], cwd=ROOT, capture_output=True, text=True, check=True)
        return bool(out.stdout.strip())
    except (OSError, subprocess.CalledProcessError):
        return False


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=100, help="seeded episodes per field and policy (seeds 0..n-1)")
    ap.add_argument("--fields", nargs="+", default=list(FIELDS), help="conf/domain names")
    ap.add_argument("--policy", nargs="+", default=list(POLICIES), choices=POLICIES)
    ap.add_argument("--particles", type=int, nargs="+", default=[100, 500], help="M for BAMCP-G and BAMCP-PF")
    ap.add_argument("--grid", type=int, default=512, help="reference grid cells per axis")
    ap.add_argument("--max-steps", type=int, default=None, help="cut episodes short (default: the step limit)")
    ap.add_argument("--quick", action="store_true", help="2 episodes, 6 steps, a 64-cell grid, M = 20 and 50")
    ap.add_argument("--out", default=str(OUT), help="output folder")
    args = ap.parse_args(argv)
    if args.quick:
        args.episodes, args.max_steps, args.grid, args.particles = 2, 6, 64, [20, 50]
    ms = sorted(set(args.particles))
    out_dir = Path(args.out)
    stem = STEM + ("_quick" if args.quick else "")
    grid = Grid(args.grid)
    load0, t_start = os.getloadavg(), time.perf_counter()
    summary = {
        "command": "python benchmarks/chapters/ch5_likelihood_sharpness.py"
        + (" --quick" if args.quick else f" --episodes {args.episodes} --policy {' '.join(args.policy)}")
        + ("" if args.quick else f" --grid {args.grid} --particles {' '.join(map(str, ms))}")
        + ("" if args.quick else f" --fields {' '.join(args.fields)}")
        + ("" if args.quick or args.max_steps is None else f" --max-steps {args.max_steps}"),
        "commit": _commit(),
        "working_tree_dirty": _dirty(),
        "date": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
        "loadavg_start": list(load0),
        "policies": list(args.policy),
        "episodes": args.episodes,
        "grid": args.grid,
        "particles": ms,
        "max_steps": args.max_steps,
        "ess_collapsed": ESS_COLLAPSED,
        "results": [],
    }
    all_rows: list[dict] = []
    for policy in args.policy:
        for field in args.fields:
            t0 = time.perf_counter()
            problem = domain_problem(field)
            by_seed = {}
            for seed in range(args.episodes):
                by_seed[seed] = episode_rows(problem, field, seed, ms, grid, policy, args.max_steps)
                all_rows.extend(by_seed[seed])
            secs = time.perf_counter() - t0
            summary["results"].append(
                {
                    "policy": policy,
                    "field": field,
                    "episodes": args.episodes,
                    "seconds": round(secs, 1),
                    "degree_cap": problem.model.degree_cap,
                    "max_steps": problem.max_steps,
                    "summary": summarise(by_seed, ms),
                }
            )
            print(f"{policy} / {field}: {args.episodes} episodes in {secs:.0f} s", flush=True)
    summary["seconds"] = round(time.perf_counter() - t_start, 1)
    summary["loadavg_end"] = list(os.getloadavg())
    out_dir.mkdir(parents=True, exist_ok=True)
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(all_rows[0]), lineterminator="\n")
    writer.writeheader()
    for r in all_rows:
        writer.writerow({k: ("" if v is None else f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    # mtime=0: the same rows give the same bytes (a re-run does not show as a change)
    (out_dir / f"{stem}.csv.gz").write_bytes(gzip.compress(buf.getvalue().encode(), mtime=0))
    atomic_write_text(out_dir / f"{stem}.json", json.dumps(summary, indent=1))
    table = markdown(summary, ms)
    header = (
        f"<!-- {summary['command']}; commit {summary['commit']}{' (dirty tree)' if summary['working_tree_dirty'] else ''}, "
        f"{summary['date']}, load average {load0[0]:.2f} -> {summary['loadavg_end'][0]:.2f}, {summary['seconds']:.0f} s -->\n\n"
    )
    atomic_write_text(out_dir / f"{stem}.md", header + table)
    print(table)
    return summary


if __name__ == "__main__":
    main()
