"""Ch.5 post-processing: the SeaGrid table (ours vs the seed's Table 1), the Grid5 table, and
the scaling report (cost at the best M, and the measured belief-update time per decision).

Everything reads ``summary.json`` of an eval run; :func:`update_times` also re-times the three
beliefs on fresh trajectories of the skill-chain family, because episodes.csv records planning
time only (the belief update happens between decisions, outside the planner's wall time, as in
seed Algorithm 1).
"""

from __future__ import annotations

import time
from collections import defaultdict

import numpy as np

# Seed Ch.5 Table 1 (SeaGrid, 100 runs, T = 90 s): failure rate and mean cost ± s.e.
# None: the seed printed "—" (every run failed, so no mean cost).
SEED_TABLE1 = {
    ("hp2", None): (0.0, (17.6, 0.435)),
    ("bamcp_g", 100): (1.0, None),
    ("bamcp_g", 200): (1.0, None),
    ("bamcp_g", 300): (0.85, (58.7, 3.64)),
    ("bamcp_g", 400): (0.85, (50.3, 3.53)),
    ("bamcp_g", 500): (0.9, (37.5, 3.32)),
    ("bamcp_pf", 100): (0.74, (49.6, 2.64)),
    ("bamcp_pf", 200): (0.8, (55.2, 2.85)),
    ("bamcp_pf", 300): (0.64, (48.8, 2.52)),
    ("bamcp_pf", 400): (0.74, (44.1, 2.73)),
    ("bamcp_pf", 500): (0.77, (41.8, 2.71)),
}
LABEL = {"hp2": "HP²-MDP", "bamcp_g": "BAMCP-G", "bamcp_pf": "BAMCP-PF"}


def _cost_cell(row: dict) -> str:
    return f"{-row['mean']:.1f} ± {row['sem']:.2f}"


def _pooled(rows: list[dict]) -> dict:
    """Pool rows of one planner run at several settings (HP² is re-run at every M)."""
    n = sum(r["n"] for r in rows)
    mean = sum(r["mean"] * r["n"] for r in rows) / n
    # Within-row variances from sem, plus the spread of the row means: the pooled sample variance.
    ss = sum((r["sem"] ** 2 * r["n"]) * (r["n"] - 1) + r["n"] * (r["mean"] - mean) ** 2 for r in rows)
    sem = float(np.sqrt(ss / (n - 1) / n)) if n > 1 else float("nan")
    fail = sum(r["failure_rate"] * r["n"] for r in rows) / n
    secs = sum(r["mean_decision_seconds"] * r["n"] for r in rows) / n
    sims = sum(r["simulations_per_decision"] * r["n"] for r in rows) / n
    return {
        "n": n,
        "mean": mean,
        "sem": sem,
        "ci95_low": mean - 1.96 * sem,
        "ci95_high": mean + 1.96 * sem,
        "failure_rate": fail,
        "mean_decision_seconds": secs,
        "simulations_per_decision": sims,
    }


def by_seed(episode_rows: list[dict], planner: str = "hp2", where=None) -> dict:
    """One row for a planner re-run at several settings on the same seeds (HP² at every M).

    The re-runs share their seeds (the same θ and world streams), so they are not independent:
    each seed's returns are averaged first and the s.e. is taken over the seeds.

    Args:
        episode_rows: rows of episodes.csv (:class:`~hybridsa.experiments.results.EpisodesFile`).
        where: optional ``setting dict -> bool`` filter (e.g. one N of the scaling sweep).
    """
    import json

    from hybridsa.experiments.equivalence import t_interval

    per: dict[int, list] = defaultdict(list)
    fails, secs, sims = [], [], []
    for r in episode_rows:
        if r["planner"] == planner and (where is None or where(json.loads(r["setting"]))):
            per[r["seed"]].append(r["return"])
            fails.append(r["failed"])
            secs.append(r["mean_decision_seconds"])
            sims.append(r["simulations"])
    x = np.array([np.mean(v) for v in per.values()])
    n = len(x)
    sem = float(x.std(ddof=1) / np.sqrt(n)) if n > 1 else float("nan")
    mean, low, high = t_interval(x)
    return {
        "n": n,
        "mean": mean,
        "sem": sem,
        "ci95_low": low,
        "ci95_high": high,
        "failure_rate": float(np.mean(fails)),
        "mean_decision_seconds": float(np.mean(secs)),
        "simulations_per_decision": float(np.mean(sims)),
        "reruns": len(fails) / max(n, 1),
    }


def comparison_rows(
    summary: dict, key: str = "num_particles", episode_rows: list[dict] | None = None
) -> list[tuple[str, int | None, dict]]:
    """``[(planner, M or None, row)]``: HP² once (its re-runs at every M averaged per seed when
    ``episode_rows`` are given, else pooled), the particle planners per M."""
    hp2 = [r for r in summary["rows"] if r["planner"] == "hp2"]
    if hp2 and episode_rows is not None:
        out = [("hp2", None, by_seed(episode_rows))]
    else:
        out = [("hp2", None, _pooled(hp2))] if hp2 else []
    for name in ("bamcp_g", "bamcp_pf"):
        rows = sorted((r for r in summary["rows"] if r["planner"] == name), key=lambda r: r["setting"][key])
        out += [(name, r["setting"][key], r) for r in rows]
    return out


def seagrid_table(summary: dict, episode_rows: list[dict] | None = None) -> str:
    """Markdown: ours (failure rate, mean cost ± s.e., 95% CI, s/decision, sims/decision) vs the seed."""
    lines = [
        (
            "| algorithm | M | failure rate (ours) | mean cost ± s.e. (ours) | 95% CI of cost (ours) | "
            "s / decision | sims / decision | failure rate (seed) | mean cost ± s.e. (seed) |"
        ),
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name, m, r in comparison_rows(summary, episode_rows=episode_rows):
        seed = SEED_TABLE1.get((name, m))
        sf = f"{seed[0]:.2f}" if seed else "n/a"
        sc = (f"{seed[1][0]} ± {seed[1][1]}" if seed[1] else "—") if seed else "n/a"
        lines.append(
            f"| {LABEL[name]} | {m if m is not None else '—'} | {r['failure_rate']:.2f} | {_cost_cell(r)} | "
            f"[{-r['ci95_high']:.1f}, {-r['ci95_low']:.1f}] | {r['mean_decision_seconds']:.3f} | "
            f"{r['simulations_per_decision']:.0f} | {sf} | {sc} |"
        )
    n = summary["rows"][0]["n"] if summary["rows"] else 0
    lines.append("")
    lines.append(
        f"Ours: {n} runs per row; HP² is re-run at every M on the same seeds, its row averages the "
        "re-runs per seed (s.e. over seeds); costs = -return; 95% CI from the t distribution. "
        "Seed: 100 runs, T = 90 s per decision."
    )
    return "\n".join(lines) + "\n"


def grid5_table(summary: dict, episode_rows: list[dict] | None = None) -> str:
    """Markdown: mean cost ± s.e. and failure rate per planner and M (Grid5, seed Fig. 3)."""
    lines = [
        "| algorithm | M | mean cost ± s.e. | 95% CI of cost | failure rate | s / decision | sims / decision |",
        "|---|---|---|---|---|---|---|",
    ]
    for name, m, r in comparison_rows(summary, episode_rows=episode_rows):
        lines.append(
            f"| {LABEL[name]} | {m if m is not None else '—'} | {_cost_cell(r)} | "
            f"[{-r['ci95_high']:.1f}, {-r['ci95_low']:.1f}] | {r['failure_rate']:.2f} | "
            f"{r['mean_decision_seconds']:.3f} | {r['simulations_per_decision']:.0f} |"
        )
    return "\n".join(lines) + "\n"


def paired_table(episode_rows: list[dict], key: str = "num_particles") -> str:
    """Markdown: paired cost differences (particle planner - HP²) on the same seeds and setting.

    Every planner meets the same θ and the same world stream for a seed (common random numbers),
    so the per-seed difference is a paired sample; a positive difference means HP² cost less.
    """
    import json

    from hybridsa.experiments.equivalence import t_interval

    hp2 = {(r["setting"], r["seed"]): r["return"] for r in episode_rows if r["planner"] == "hp2"}
    groups: dict[tuple[str, int], list[float]] = defaultdict(list)
    for r in episode_rows:
        if r["planner"] != "hp2" and (r["setting"], r["seed"]) in hp2:
            m = json.loads(r["setting"])[key]
            groups[(r["planner"], m)].append(hp2[(r["setting"], r["seed"])] - r["return"])
    lines = ["| algorithm | M | pairs | cost - HP² cost (mean ± s.e.) | 95% CI |", "|---|---|---|---|---|"]
    for (name, m), d in sorted(groups.items()):
        d = np.asarray(d)
        sem = d.std(ddof=1) / np.sqrt(len(d)) if len(d) > 1 else float("nan")
        mean, low, high = t_interval(d)
        lines.append(f"| {LABEL[name]} | {m} | {len(d)} | {mean:+.2f} ± {sem:.2f} | [{low:+.2f}, {high:+.2f}] |")
    return "\n".join(lines) + "\n"


def scaling_rows(
    summary: dict, episode_rows: list[dict] | None = None
) -> dict[int, dict[str, tuple[int | None, dict]]]:
    """``{N: {planner: (best M or None, row)}}``: HP² (per-seed averaged over its re-runs when
    ``episode_rows`` are given, else pooled), each particle method at its best M."""
    by_n: dict[int, dict[str, list]] = defaultdict(lambda: defaultdict(list))
    for r in summary["rows"]:
        by_n[r["setting"]["num_params"]][r["planner"]].append(r)
    out = {}
    for n, per in sorted(by_n.items()):
        out[n] = {}
        if "hp2" in per:
            out[n]["hp2"] = (
                None,
                by_seed(episode_rows, where=lambda st, n=n: st["num_params"] == n)
                if episode_rows is not None
                else _pooled(per["hp2"]),
            )
        for name in ("bamcp_g", "bamcp_pf"):
            if per.get(name):
                best = max(per[name], key=lambda r: r["mean"])
                out[n][name] = (best["setting"]["num_particles"], best)
    return out


def update_times(
    num_params_list, particle_counts, steps: int = 30, repeats: int = 3, seed: int = 0, runs: int = 5
) -> dict[tuple[int, str, int | None], tuple[float, float]]:
    """Belief-update cost and accuracy on the skill chain, per (N, belief, M).

    For each of ``runs`` true θ ~ U[0,1]^N a trajectory of ``steps`` human attempts is drawn
    from the model and every belief (exact, weighted particles, particle filter) is updated along
    it.  Time: the best of ``repeats`` timings of the whole trajectory, per update (the machine
    is shared).  Error: RMS over runs of ``||E_b[θ] - E_exact[θ]||_2`` at the end.

    Returns:
        ``{(N, planner name, M or None): (seconds per update, RMS error of the posterior mean)}``.
    """
    from hybridsa.domains.skill_chain import HUMAN, make_skill_chain_problem
    from hybridsa.models.hppmdp import particle_belief
    from hybridsa.types import make_rngs

    out = {}
    for n in num_params_list:
        prob = make_skill_chain_problem(n)
        np_rng, rng = make_rngs(seed)
        acc: dict = defaultdict(lambda: [np.inf, 0.0])
        for run in range(runs):
            theta = np_rng.random(n).tolist()
            traj, s = [], 0
            for _ in range(steps):
                if prob.model.is_terminal(s):
                    s = 0
                s2 = prob.model.step(s, theta, HUMAN, rng)[0]
                traj.append((s, HUMAN, s2))
                s = s2
            beliefs = [("hp2", None, lambda prob=prob: prob.prior)]
            for m in particle_counts:
                for name, kind in (("bamcp_g", "weighted"), ("bamcp_pf", "filter")):
                    beliefs.append(
                        (
                            name,
                            m,
                            lambda kind=kind, m=m, prob=prob, run=run: particle_belief(
                                prob, kind, m, seed=run, on_deprivation="reinvigorate"
                            ),
                        )
                    )
            exact_mean = None
            for name, m, make in beliefs:
                for _ in range(repeats if run == 0 else 1):
                    b = make()
                    t0 = time.perf_counter()
                    for tr in traj:
                        b = b.update(*tr)
                    a = acc[(n, name, m)]
                    a[0] = min(a[0], (time.perf_counter() - t0) / len(traj))
                if exact_mean is None:
                    exact_mean = b.mean()
                acc[(n, name, m)][1] += float(np.sum((b.mean() - exact_mean) ** 2)) / runs
        for k, (secs, mse) in acc.items():
            out[k] = (secs, float(np.sqrt(mse)))
    return out


def scaling_table(summary: dict, times: dict, episode_rows: list[dict] | None = None) -> str:
    """Markdown: per N, HP² vs the best M of BAMCP-G / -PF: cost ± s.e., update ms, s / decision."""
    lines = [
        (
            "| N | HP² cost ± s.e. | HP² update (ms) | BAMCP-G best M | cost ± s.e. | update (ms) | "
            "BAMCP-PF best M | cost ± s.e. | update (ms) | s / decision (HP², G, PF) |"
        ),
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    times = {k: (v[0] if isinstance(v, tuple) else v) for k, v in times.items()}
    for n, per in scaling_rows(summary, episode_rows).items():
        cells = [str(n)]
        secs = []
        for name in ("hp2", "bamcp_g", "bamcp_pf"):
            if name not in per:
                cells += ["n/a"] * (2 if name == "hp2" else 3)
                continue
            m, r = per[name]
            t = times.get((n, name, m))
            if name != "hp2":
                cells.append(str(m))
            cells += [_cost_cell(r), f"{1e3 * t:.3f}" if t is not None else "n/a"]
            secs.append(f"{r['mean_decision_seconds']:.3f}")
        cells.append(", ".join(secs))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def accuracy_table(times: dict) -> str:
    """Markdown: RMS error of the posterior mean vs the exact one, per N and M (skill chain)."""
    ns = sorted({n for n, _, _ in times})
    ms = sorted({m for _, _, m in times if m is not None})
    head = " | ".join(f"{LABEL[b]} M={m}" for b in ("bamcp_g", "bamcp_pf") for m in ms)
    lines = [f"| N | {head} |", "|---" * (1 + 2 * len(ms)) + "|"]
    for n in ns:
        cells = [f"{times[(n, b, m)][1]:.3f}" for b in ("bamcp_g", "bamcp_pf") for m in ms]
        lines.append(f"| {n} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def plot_scaling(summary: dict, times: dict, path, episode_rows: list[dict] | None = None) -> None:
    """Three panels against N: mean cost (HP², best-M particles), belief-update time, and the
    RMS error of the particle posterior means against the exact belief."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = scaling_rows(summary, episode_rows)
    ns = sorted(rows)
    err = {k: v[1] for k, v in times.items()}
    times = {k: v[0] for k, v in times.items()}
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(15, 4.2))
    for name in ("hp2", "bamcp_g", "bamcp_pf"):
        pts = [(n, rows[n][name]) for n in ns if name in rows[n]]
        if not pts:
            continue
        lab = LABEL[name] + ("" if name == "hp2" else " (best M)")
        a1.errorbar(
            [n for n, _ in pts],
            [-r["mean"] for _, (m, r) in pts],
            yerr=[1.96 * r["sem"] for _, (m, r) in pts],
            marker="o",
            capsize=3,
            label=lab,
        )
    a1.set_xlabel("latent parameters N")
    a1.set_ylabel("mean cost (95% CI)")
    a1.grid(alpha=0.3)
    a1.legend(fontsize=8)
    ms = sorted({m for (_, _, m) in times if m is not None})
    a2.plot(ns, [1e3 * times[(n, "hp2", None)] for n in ns], marker="o", label=LABEL["hp2"])
    for name, style in (("bamcp_g", "--"), ("bamcp_pf", ":")):
        for m in ms:
            a2.plot(ns, [1e3 * times[(n, name, m)] for n in ns], style, marker=".", label=f"{LABEL[name]} M={m}")
    a2.set_yscale("log")
    a2.set_xlabel("latent parameters N")
    a2.set_ylabel("belief update per decision (ms)")
    a2.grid(alpha=0.3)
    a2.legend(fontsize=7)
    for name, style in (("bamcp_g", "--"), ("bamcp_pf", ":")):
        for m in ms:
            a3.plot(ns, [err[(n, name, m)] for n in ns], style, marker=".", label=f"{LABEL[name]} M={m}")
    a3.set_xlabel("latent parameters N")
    a3.set_ylabel("RMS error of posterior mean vs exact")
    a3.grid(alpha=0.3)
    a3.legend(fontsize=7)
    fig.suptitle(summary.get("experiment", "ch5_scaling"))
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


# --------------------------------------------------------------------------- issue #17 fields
# Table 1 / Fig. 3 on the fields where θ matters (conf/experiment/ch5_seagrid_strait.yaml,
# ch5_grid5_hard.yaml): every particle setting is its own planner name (``bamcp_g_thesis_M300``), so HP²
# runs once; every row shares the seeds (common random numbers).
FIELD_LABEL = {
    "theta_blind": "θ-blind (prior-mean θ policy)",
    "theta_blind_best": "θ-blind (best stationary policy)",
    "clairvoyant": "clairvoyant (true θ)",
    "hp2": "HP²-MDP",
    "bamcp_g_thesis": "BAMCP-G (thesis)",
    "bamcp_pf_thesis": "BAMCP-PF (thesis)",
    "sosas": "SO-SAS (MC₁ or MC₂)",
}
_ORDER = ("theta_blind", "theta_blind_best", "clairvoyant", "hp2", "sosas", "bamcp_g_thesis", "bamcp_pf_thesis")


def split_name(planner: str) -> tuple[str, int | None]:
    """``'bamcp_g_thesis_M300'`` -> ``('bamcp_g_thesis', 300)``; names without ``_M<int>`` -> ``(name, None)``."""
    import re

    m = re.fullmatch(r"(.+)_M(\d+)", planner)
    return (m.group(1), int(m.group(2))) if m else (planner, None)


def _t_interval(x: np.ndarray) -> tuple[float, float, float, float]:
    """(mean, s.e., 95 % low, 95 % high) from the t distribution; s.e. and interval nan for n < 2."""
    from hybridsa.experiments.equivalence import t_interval

    n = len(x)
    sem = float(x.std(ddof=1) / np.sqrt(n)) if n > 1 else float("nan")
    mean, low, high = t_interval(x)
    return mean, sem, low, high


def field_rows(episode_rows: list[dict]) -> list[dict]:
    """Per planner (baselines first, then HP², then the particles by M): n, cost (= -return) mean, s.e. and
    95 % interval, failure rate, and the per-decision time split (total, real belief update, root sampling)."""
    per: dict[str, list[dict]] = defaultdict(list)
    for r in episode_rows:
        per[r["planner"]].append(r)

    def key(name):
        base, m = split_name(name)
        return (_ORDER.index(base) if base in _ORDER else len(_ORDER), base, m or 0)

    out = []
    for name in sorted(per, key=key):
        rs = per[name]
        cost = np.array([-float(r["return"]) for r in rs])
        mean, sem, lo, hi = _t_interval(cost)
        base, m = split_name(name)
        out.append(
            {
                "planner": name,
                "base": base,
                "M": m,
                "n": len(rs),
                "cost": mean,
                "sem": sem,
                "ci95": [lo, hi],
                "failure_rate": float(np.mean([_truthy(r["failed"]) for r in rs])),
                "steps": float(np.mean([float(r["steps"]) for r in rs])),
                "decision_s": float(np.mean([float(r["mean_decision_seconds"]) for r in rs])),
                "update_s": float(np.mean([float(r["update_seconds"]) for r in rs])),
                "sampling_s": float(np.mean([float(r["sampling_seconds"]) for r in rs])),
                "sims": float(np.mean([float(r["simulations"]) for r in rs])),
                "deprivations": float(np.mean([float(r["deprivations"]) for r in rs])),
            }
        )
    return out


def _truthy(v) -> bool:
    return v is True or str(v).lower() in ("true", "1")


def field_paired(episode_rows: list[dict], reference: str = "hp2", against=None) -> list[dict]:
    """Paired differences on shared seeds: ``d = cost(other) - cost(reference)`` (positive: the reference
    cheaper), its mean, s.e. and 95 % t interval, and the failure-rate difference ``other - reference``.

    Args:
        against: predicate on planner names choosing the others (default: the particle planners, ``_M<int>``).
    """
    against = against or (lambda name: split_name(name)[1] is not None)
    ref = {r["seed"]: r for r in episode_rows if r["planner"] == reference}
    groups: dict[str, list[tuple[float, float]]] = defaultdict(list)
    for r in episode_rows:
        if r["seed"] in ref and r["planner"] != reference and against(r["planner"]):
            h = ref[r["seed"]]
            groups[r["planner"]].append(
                (float(h["return"]) - float(r["return"]), float(_truthy(r["failed"])) - float(_truthy(h["failed"])))
            )
    out = []
    for name in sorted(groups, key=lambda n: (split_name(n)[0] != "hp2", split_name(n)[0], split_name(n)[1] or 0)):
        d = np.array(groups[name])
        mean, sem, lo, hi = _t_interval(d[:, 0])
        out.append(
            {
                "planner": name,
                "base": split_name(name)[0],
                "M": split_name(name)[1],
                "pairs": len(d),
                "mean": mean,
                "sem": sem,
                "ci95": [lo, hi],
                "failure_diff": float(d[:, 1].mean()),
            }
        )
    return out


def point_of(row: dict) -> str:
    """The swept setting of an episodes.csv row without its budget, as sorted JSON (``{}`` for none)."""
    import json

    st = {k: v for k, v in json.loads(row["setting"]).items() if k != "budget"}
    return json.dumps(st, sort_keys=True)


def field_table(episode_rows: list[dict]) -> str:
    """Markdown: per swept setting (budgets aside), the per-planner table and the paired tables (see
    :func:`field_rows`, :func:`field_paired`); one section per setting when there are several."""
    import json

    points = sorted({point_of(r) for r in episode_rows})
    if len(points) > 1:
        out = []
        for pt in points:
            title = ", ".join(f"{k} = {v}" for k, v in json.loads(pt).items())
            out.append(f"### {title}\n\n" + _field_table([r for r in episode_rows if point_of(r) == pt], title))
        return "\n".join(out)
    return _field_table(episode_rows)


def _field_table(episode_rows: list[dict], point: str = "") -> str:
    lines = [
        (
            "| algorithm | M | runs | failure rate | mean cost ± s.e. | 95% CI of cost | s / decision | "
            "update s / decision | sampling s / decision | sims / decision |"
        ),
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in field_rows(episode_rows):
        lines.append(
            f"| {FIELD_LABEL.get(r['base'], r['base'])} | {r['M'] if r['M'] is not None else '—'} | "
            f"{r['n']} | {r['failure_rate']:.2f} | {r['cost']:.1f} ± {r['sem']:.2f} | "
            f"[{r['ci95'][0]:.1f}, {r['ci95'][1]:.1f}] | {r['decision_s']:.3f} | {r['update_s']:.4f} | "
            f"{r['sampling_s']:.4f} | {r['sims']:.0f} |"
        )
    paired = field_paired(episode_rows)
    if paired:  # particle planners in the run
        lines += [
            "",
            "Paired on seeds (the same θ and world stream per seed):",
            "",
            (
                "| algorithm | M | pairs | particle cost − HP² cost (mean ± s.e.) | 95% CI | HP² − particle cost, 95% CI "
                "| failure rate, particle − HP² |"
            ),
            "|---|---|---|---|---|---|---|",
        ]
        for p in paired:
            lo, hi = p["ci95"]
            lines.append(
                f"| {FIELD_LABEL.get(p['base'], p['base'])} | {p['M']} | {p['pairs']} | "
                f"{p['mean']:+.2f} ± {p['sem']:.2f} | [{lo:+.2f}, {hi:+.2f}] | [{-hi:+.2f}, {-lo:+.2f}] | "
                f"{p['failure_diff']:+.2f} |"
            )
    names = {r["planner"] for r in episode_rows}
    if "sosas" in names and "hp2" in names:
        lines += [
            "",
            "§4.1, paired on seeds: SO-SAS (belief over {MC₁, MC₂}) against the simplex HP²-MDP:",
            "",
            (
                "| algorithm | setting | pairs | SO-SAS cost − HP² cost (mean ± s.e.) | 95% CI | "
                "failure rate, SO-SAS − HP² |"
            ),
            "|---|---|---|---|---|---|",
        ]
        for p in field_paired(episode_rows, against=lambda n: n == "sosas"):
            lo, hi = p["ci95"]
            lines.append(
                f"| SO-SAS | {point or '—'} | {p['pairs']} | {p['mean']:+.2f} ± {p['sem']:.2f} | [{lo:+.2f}, {hi:+.2f}] | "
                f"{p['failure_diff']:+.2f} |"
            )
    blind = "theta_blind_best" if "theta_blind_best" in names else "theta_blind"
    if blind in names:
        searching = {r["planner"] for r in episode_rows if float(r["simulations"]) > 0}
        lines += [
            "",
            (
                f"Learning θ, paired on seeds: θ-blind ({blind}) cost − planner cost (positive: the planner "
                "learned enough θ to beat the θ-blind policy):"
            ),
            "",
            "| algorithm | M | pairs | θ-blind cost − cost (mean ± s.e.) | 95% CI |",
            "|---|---|---|---|---|",
        ]
        for p in field_paired(episode_rows, reference=blind, against=lambda n: n in searching):
            lo, hi = p["ci95"]
            # field_paired gives cost(planner) - cost(θ-blind); the table states θ-blind - planner.
            lines.append(
                f"| {FIELD_LABEL.get(p['base'], p['base'])} | {p['M'] if p['M'] is not None else '—'} | "
                f"{p['pairs']} | {-p['mean']:+.2f} ± {p['sem']:.2f} | [{-hi:+.2f}, {-lo:+.2f}] |"
            )
    return "\n".join(lines) + "\n"
