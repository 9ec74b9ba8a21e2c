"""The standard problems at the published protocol (1 s per step): ours beside the published values, from episodes.

    python -m hybridsa.experiments.published_table [--write]

Two sections of docs/standard_problems.md: the 1 s per step table below, and the scoreboard beside the published
values (:func:`render_scoreboard`: the scoreboard's committed summaries with the 1 s per step column).

Each row reads the committed episodes of one ``experiment=standard_published`` run at 1 s per decision
(``results/standard_problems/published_1s/<domain>/episodes.csv.gz``; the command is in that folder's README) and
prints the mean discounted return of POMCP as published (``pomcp_published``: knowledge levels, c = reward range,
horizon 90) with its 95 % t-interval, the simulations per decision, and the published values beside it. The target
is the issue's: met when the mean reaches it, and the interval says how sure that is. ``--write`` replaces the
section between the markers of docs/standard_problems.md; tests/experiments/test_published_table.py fails when the
section differs from what the committed files give.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np
from scipy import stats

from hybridsa.experiments.paired import arm_returns
from hybridsa.experiments.repo import REPO_ROOT

BEGIN, END = "<!-- published-1s:begin -->", "<!-- published-1s:end -->"
DOC = "docs/standard_problems.md"
ARM = "pomcp_published"
MIN_EPISODES = 100
#: problem -> (folder under results/standard_problems/published_1s, target or None, published POMCP's mean or None,
#: the published values in words)
ROWS = {
    "RockSample(7,8)": ("rocksample_7_8", 20.0, 20.71, "POMCP 20.71 ± 0.21; SARSOP 21.39 ± 0.01"),
    "RockSample(11,11)": ("rocksample_11_11", 19.5, 20.01, "POMCP 20.01 ± 0.23; SARSOP 21.56 ± 0.11"),
    "RockSample(15,15)": ("rocksample_15_15", 15.0, 15.32, "POMCP 15.32 ± 0.28; AdaOPS 17.16 ± 0.21"),
    "Tag": ("tag", None, None, "QMDP −16.77; PBVI −9.18; Perseus −6.17"),
}
SOURCES = (
    "Published values: POMCP and SARSOP from Silver & Veness 2010, Table 1 (1 s per step for the online planners); "
    "AdaOPS from BetaZero.jl's RockSample script; Tag from the PBVI and Perseus papers. All are secondary "
    'transcripts (section "Published values" above says where each was read); ± is a standard error.'
)


def row_of(root: Path, folder: str) -> dict | None:
    """Mean, 95 % t-interval, episodes and mean simulations per decision of ``pomcp_published`` in ``folder``'s
    committed episodes, or None when the run is not committed."""
    from hybridsa.experiments.findings import Sources

    path = f"results/standard_problems/published_1s/{folder}/episodes.csv.gz"
    if not (root / path).is_file():
        return None
    rows = Sources(root).episode_rows(path)
    ret = np.array(list(arm_returns(rows, ARM).values()))
    sims = np.array(list(arm_returns(rows, ARM, "simulations").values()))
    n = len(ret)
    half = float(stats.t.ppf(0.975, n - 1) * ret.std(ddof=1) / math.sqrt(n))
    return {"n": n, "mean": float(ret.mean()), "lo": float(ret.mean() - half), "hi": float(ret.mean() + half)} | {
        "sims": float(sims.mean()),
        "source": path,
    }


def render(root: Path = REPO_ROOT) -> str:
    """The section, markers included."""
    lines = [
        BEGIN,
        "",
        "| problem | POMCP as published here, 1 s per step [95 % CI] | episodes | sims / decision | target | published |",
        "| --- | --- | ---: | ---: | --- | --- |",
    ]
    readings = []
    for problem, (folder, target, pomcp, published) in ROWS.items():
        r = row_of(root, folder)
        if r is not None and target is not None:
            inside = [
                f"{k} {v:g}" for k, v in (("the target", target), ("published POMCP", pomcp)) if r["lo"] <= v <= r["hi"]
            ]
            readings.append(
                f"{problem}: the 95 % interval contains {' and '.join(inside)}, so {r['n']} episodes cannot separate them."
                if inside
                else f"{problem}: the 95 % interval lies {'above' if r['lo'] > target else 'below'} the target."
            )
        if r is None:
            ours, n, sims = "not run yet", "", ""
            verdict = "" if target is None else f"≥ {target:g}: not run"
        else:
            ours = f"{r['mean']:.2f} [{r['lo']:.2f}, {r['hi']:.2f}]"
            n, sims = str(r["n"]), f"{r['sims']:,.0f}"
            if target is None:
                verdict = ""
            elif r["n"] < MIN_EPISODES:  # the protocol: at least 100 episodes before a target is judged
                verdict = f"≥ {target:g}: not judged ({r['n']} < {MIN_EPISODES} episodes)"
            else:
                verdict = f"≥ {target:g}: {'met' if r['mean'] >= target else 'missed'}"
        lines.append(f"| {problem} | {ours} | {n} | {sims} | {verdict} | {published} |")
    lines += [""] + ([" ".join(readings), ""] if readings else []) + [SOURCES, "", END]
    return "\n".join(lines) + "\n"


SCORE_BEGIN, SCORE_END = "<!-- scoreboard:begin -->", "<!-- scoreboard:end -->"
#: problem -> (scoreboard domain, published_1s folder, the published values in words with their sources)
SCOREBOARD = {
    "Tiger-60": ("tiger60", None, "- (not found)"),
    "Tag": ("tag", "tag", "QMDP −16.77, PBVI −9.18, Perseus −6.17 (no POMCP value found)"),
    "RockSample(7,8)": (
        "rocksample_7_8",
        "rocksample_7_8",
        "POMCP 20.71 ± 0.21, SARSOP 21.39 ± 0.01, AEMS2 21.37 ± 0.22, HSVI-BFS 21.46 ± 0.22, PO-Rollout 9.46 ± 0.27",
    ),
    "RockSample(11,11)": (
        "rocksample_11_11",
        "rocksample_11_11",
        "POMCP 20.01 ± 0.23, SARSOP 21.56 ± 0.11, PO-Rollout 8.70 ± 0.29",
    ),
    "RockSample(15,15)": ("rocksample_15_15", "rocksample_15_15", "POMCP 15.32 ± 0.28; AdaOPS 17.16 ± 0.21"),
}


def _summaries(root: Path, domain: str) -> list[dict]:
    """Every row of the committed scoreboard summaries of ``domain`` (results/standard_problems/scoreboard_*.json)."""
    out = []
    for f in sorted((root / "results" / "standard_problems").glob(f"scoreboard_{domain}_*.json")):
        data = json.loads(f.read_text())
        if data["domain"] == domain:
            out += data["rows"]
    return out


def _means(rows: list[dict], planner: str, budgets) -> str:
    got = {r["budget"]: r["mean"] for r in rows if r["planner"] == planner}
    cells = [f"{got[b]:.1f}" if b in got else "-" for b in budgets]
    return "-" if all(c == "-" for c in cells) else " / ".join(cells)


def _interval(rows: list[dict], planner: str) -> str:
    r = next((r for r in rows if r["planner"] == planner), None)
    return "-" if r is None else f"{r['mean']:.1f} [{r['ci95'][0]:.1f}, {r['ci95'][1]:.1f}]"


def _equal_time(rows: list[dict]) -> str:
    timed = {r["planner"]: r for r in rows if isinstance(r["budget"], float)}
    c, p = timed.get("POMCP (compiled)"), timed.get("POMCP (python)")
    if c is None or p is None:
        return "-"
    return (
        f"{c['budget']:g} s: {c['mean']:.1f} ({c['sims_per_decision']:,.0f} sims) vs {p['mean']:.1f} "
        f"({p['sims_per_decision']:,.0f} sims)"
    )


def render_scoreboard(root: Path = REPO_ROOT) -> str:
    """The scoreboard beside the published values, markers included: the scoreboard's committed summaries (one per
    run: mean, sd and n of each row) and the 1 s per step episodes above."""
    lines = [
        SCORE_BEGIN,
        "",
        (
            "| problem | POMCP 100 / 1,000 / 10,000 sims | POMCP equal time: compiled vs Python | POMCP as published, "
            "1 s per step | guided (trained net) 100 / 1,000 sims | PPO (torchrl) | exact | random | published |"
        ),
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for problem, (domain, folder, published) in SCOREBOARD.items():
        rows = _summaries(root, domain)
        one_s = row_of(root, folder) if folder else None
        cells = [
            _means(rows, "POMCP (compiled)", (100, 1000, 10000)),
            _equal_time(rows),
            "-" if one_s is None else f"{one_s['mean']:.2f} [{one_s['lo']:.2f}, {one_s['hi']:.2f}] ({one_s['n']})",
            _means(rows, "guided (trained net)", (100, 1000)),
            _interval(rows, "PPO (torchrl)"),
            _interval(rows, "exact (finite horizon)"),
            _interval(rows, "random"),
            published,
        ]
        lines.append(f"| {problem} | " + " | ".join(cells) + " |")
    lines += [
        "",
        "Ours: the scoreboard's summaries `results/standard_problems/scoreboard_<domain>_<group>.json` (each row's mean, "
        "standard deviation and episodes; the per-episode returns of these runs were not kept) and, for 1 s per step, "
        "the episodes of `results/standard_problems/published_1s/` (episodes in parentheses). Every row of every "
        "summary: `python -m hybridsa.experiments.scoreboard --table`. " + SOURCES,
        "",
        SCORE_END,
    ]
    return "\n".join(lines) + "\n"


def section(text: str, begin: str = BEGIN, end: str = END) -> str:
    i, j = text.find(begin), text.find(end)
    if i < 0 or j < i:
        raise ValueError(f"{DOC} has no {begin} ... {end} section")
    return text[i : j + len(end)] + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help=f"replace the section of {DOC}")
    args = ap.parse_args(argv)
    doc = REPO_ROOT / DOC
    text = doc.read_text()
    for render_section, begin, end in ((render, BEGIN, END), (render_scoreboard, SCORE_BEGIN, SCORE_END)):
        new = render_section()
        text = text.replace(section(text, begin, end).rstrip("\n"), new.rstrip("\n"))
        print(new, end="")
    if args.write:
        doc.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
