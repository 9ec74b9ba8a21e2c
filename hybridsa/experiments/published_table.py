"""The standard problems at the published protocol (1 s per step): ours beside the published values, from episodes.

    python -m hybridsa.experiments.published_table [--write]

Three sections of docs/standard_problems.md: the 1 s per step table below (also in the README), learned guidance at
that protocol (:func:`render_guided`), and the scoreboard beside the published values (:func:`render_scoreboard`).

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
import sys
from pathlib import Path

import numpy as np

from hybridsa.experiments.equivalence import t_interval
from hybridsa.experiments.paired import arm_returns
from hybridsa.experiments.repo import REPO_ROOT

BEGIN, END = "<!-- published-1s:begin -->", "<!-- published-1s:end -->"
DOC = "docs/standard_problems.md"
README = "README.md"
ARM = "pomcp_published"
MIN_EPISODES = 100
#: problem -> (folder under results/standard_problems/published_1s, target or None, the published values the
#: interval is read against, the published values in words)
ROWS = {
    "RockSample(7,8)": ("rocksample_7_8", 20.0, {"published POMCP": 20.71}, "POMCP 20.71 ± 0.21; SARSOP 21.39 ± 0.01"),
    "RockSample(11,11)": (
        "rocksample_11_11",
        19.5,
        {"published POMCP": 20.01},
        "POMCP 20.01 ± 0.23; SARSOP 21.56 ± 0.11",
    ),
    "RockSample(15,15)": (
        "rocksample_15_15",
        15.0,
        {"published POMCP": 15.32, "AdaOPS": 17.16},
        "POMCP 15.32 ± 0.28; AdaOPS 17.16 ± 0.21",
    ),
    "Tag": ("tag", None, {"QMDP": -16.77, "PBVI": -9.18, "Perseus": -6.17}, "QMDP −16.77; PBVI −9.18; Perseus −6.17"),
}
SOURCES = (
    "Published values: POMCP and SARSOP from Silver & Veness 2010, Table 1 (1 s per step for the online planners); "
    "AdaOPS from BetaZero.jl's RockSample script; Tag from the PBVI and Perseus papers. All are secondary "
    'transcripts (docs/standard_problems.md, section "Published values", says where each was read); ± is a standard error.'
)


def row_of(root: Path, folder: str) -> dict | None:
    """Mean, 95 % t-interval, episodes and mean simulations per decision of ``pomcp_published`` in ``folder``'s
    committed episodes, or None when the run is not committed."""
    from hybridsa.experiments.findings import Sources

    path = f"results/standard_problems/published_1s/{folder}/episodes.csv.gz"
    if not (root / path).is_file():
        return None
    return arm_stats(Sources(root).episode_rows(path), ARM) | {"source": path}


def reading(problem: str, r: dict, values: dict[str, float]) -> str:
    """One sentence placing the 95 % interval ``r`` against named values: which it contains (the episodes cannot
    separate those), and which lie below or above it."""
    inside = [f"{k} {v:g}" for k, v in values.items() if r["lo"] <= v <= r["hi"]]
    below = [f"{k} {v:g}" for k, v in values.items() if v < r["lo"]]
    above = [f"{k} {v:g}" for k, v in values.items() if v > r["hi"]]
    parts = ([f"lies above {' and '.join(below)}"] if below else []) + (
        [f"lies below {' and '.join(above)}"] if above else []
    )
    if inside:
        parts.append(f"contains {' and '.join(inside)}, so {r['n']} episodes cannot separate them")
    return f"{problem}: the 95 % interval {'; it '.join(parts)}."


def render(root: Path = REPO_ROOT) -> str:
    """The section, markers included."""
    lines = [
        BEGIN,
        "",
        "| problem | POMCP as published here, 1 s per step [95 % CI] | episodes | sims / decision | target | published |",
        "| --- | --- | ---: | ---: | --- | --- |",
    ]
    readings = []
    for problem, (folder, target, refs, published) in ROWS.items():
        r = row_of(root, folder)
        if r is not None:
            readings.append(reading(problem, r, ({"the target": target} if target is not None else {}) | refs))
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


GUIDED_BEGIN, GUIDED_END = "<!-- published-guided:begin -->", "<!-- published-guided:end -->"
#: problem -> (folder under published_1s and under the scoreboard's runs) for learned guidance at the protocol
GUIDED = {"RockSample(15,15)": "rocksample_15_15", "Tag": "tag"}
#: the arms, each with the file it is read from ({folder} filled in): guided search at 1 s per decision runs as its
#: own ``experiment=standard_published planner=pomcp_guided`` run beside POMCP as published's, and guided search at
#: 100 simulations is the scoreboard's row; they pair on seeds because the harness's seed i is the same world in
#: every run (eval.seed 0)
GUIDED_ARMS = {
    "published_1s": ("results/standard_problems/published_1s/{folder}/episodes.csv.gz", "pomcp_published@budget=1.0"),
    "guided_100": ("results/standard_problems/scoreboard/{folder}/episodes.csv.gz", "pomcp_guided@budget=100"),
    "guided_1s": ("results/standard_problems/published_1s/{folder}/episodes_guided.csv.gz", "pomcp_guided@budget=1.0"),
}


def guided_points(root: Path, folder: str) -> dict:
    """Each arm's ``{n, mean, lo, hi, sims}`` (absent when its file is not committed) and the paired differences
    ``{mean, lo, hi, n}`` of guided at 100 simulations and guided at 1 s, each minus POMCP as published at 1 s, over
    their common seeds (keys ``arms`` and ``paired``)."""
    from hybridsa.experiments.findings import Sources
    from hybridsa.experiments.paired import paired

    rows, arms = [], {}
    for name, (template, arm) in GUIDED_ARMS.items():
        path = template.format(folder=folder)
        if (root / path).is_file():
            got = [r for r in Sources(root).episode_rows(path) if _is_arm(r, arm)]
            if got:
                rows += got
                arms[name] = arm_stats(got, arm)
    diffs = {}
    for name in ("guided_100", "guided_1s"):
        if name in arms and "published_1s" in arms:
            points = paired(rows, GUIDED_ARMS[name][1], GUIDED_ARMS["published_1s"][1])
            if points:
                diffs[name] = points[0]
    return {"arms": arms, "paired": diffs}


def _is_arm(row: dict, arm: str) -> bool:
    planner, _, where = arm.partition("@")
    key, _, value = where.partition("=")
    return row["planner"] == planner and str(json.loads(row["setting"]).get(key)) == value


def render_guided(root: Path = REPO_ROOT) -> str:
    """Learned guidance at the published protocol, markers included: per problem of :data:`GUIDED`, POMCP as
    published at 1 s per step, guided search at 100 simulations and at 1 s per step, and the two paired differences
    against the first."""

    def cell(r: dict | None, digits: str = ".2f") -> str:
        if r is None:
            return "not run yet"
        sims = f"; {r['sims']:,.0f} sims" if r.get("sims") else ""  # an arm's mean simulations per decision
        return f"{r['mean']:{digits}} [{r['lo']:{digits}}, {r['hi']:{digits}}] ({r['n']}{sims})"

    lines = [
        GUIDED_BEGIN,
        "",
        (
            "| problem | POMCP as published, 1 s per step | guided, 100 sims | guided, 1 s per step | "
            "guided at 100 sims − published at 1 s, paired | guided at 1 s − published at 1 s, paired |"
        ),
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for problem, folder in GUIDED.items():
        got = guided_points(root, folder)
        arms, diffs = got["arms"], got["paired"]
        cells = [cell(arms.get(k)) for k in ("published_1s", "guided_100", "guided_1s")]
        cells += [cell(diffs.get(k), "+.2f") if k in diffs else "-" for k in ("guided_100", "guided_1s")]
        lines.append(f"| {problem} | " + " | ".join(cells) + " |")
    lines += [
        "",
        (
            "Mean discounted return [95 % t-interval] (episodes; mean simulations per decision); the paired "
            "columns are over the seeds both rows ran. Guided at 1 s per step: `results/standard_problems/published_1s/<domain>/episodes_guided.csv.gz`; "
            "guided at 100 simulations: the scoreboard's run, "
            "`results/standard_problems/scoreboard/<domain>/episodes.csv.gz`."
        ),
        "",
        GUIDED_END,
    ]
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


SCOREBOARD_RUNS = "results/standard_problems/scoreboard"
#: the scoreboard runner's row labels (summaries written before the harness run) -> the harness's planner names
_SUMMARY_NAMES = {
    "POMCP (compiled)": "pomcp",
    "guided (trained net)": "pomcp_guided",
    "PPO (torchrl)": "ppo",
    "exact (finite horizon)": "exact",
    "random": "random",
}
_TIMED_NAMES = {"POMCP (compiled)": "pomcp_time", "POMCP (python)": "pomcp_python_time"}
#: the planners the scoreboard's cells show
_SHOWN_IN_CELLS = ("pomcp", "pomcp_time", "pomcp_python_time", "pomcp_guided", "ppo", "exact", "random")


def _from_summaries(root: Path, domain: str) -> dict:
    """``{(planner, budget): {mean, lo, hi, sims}}`` from the scoreboard runner's committed summaries of ``domain``
    (results/standard_problems/scoreboard_*.json: mean and interval only, the episodes were not kept)."""
    out = {}
    for f in sorted((root / "results" / "standard_problems").glob(f"scoreboard_{domain}_*.json")):
        data = json.loads(f.read_text())
        if data["domain"] != domain:
            continue
        for r in data["rows"]:
            names = _TIMED_NAMES if isinstance(r["budget"], float) else _SUMMARY_NAMES
            if r["planner"] in names:
                lo, hi = r["ci95"]
                stats_ = {"mean": r["mean"], "lo": lo, "hi": hi, "sims": r.get("sims_per_decision")}
                out.setdefault((names[r["planner"]], r["budget"]), stats_)
    return out


def _from_episodes(root: Path, domain: str) -> dict | None:
    """``{(planner, budget): {n, mean, lo, hi, sims}}`` from ``experiment=scoreboard_<domain>``'s committed episodes
    (every ``episodes*.csv.gz`` of results/standard_problems/scoreboard/<domain>/: the simulation-budget rows and
    the equal-time rows may be separate runs, the latter on a quiet machine), or None when none is committed. A
    ``ppo_<domain>`` row reads as ``ppo``."""
    from hybridsa.experiments.findings import Sources

    folder = root / SCOREBOARD_RUNS / domain
    paths = sorted(folder.glob("episodes*.csv.gz")) if folder.is_dir() else []
    if not paths:
        return None
    out = {}
    for path in paths:
        rows = Sources(root).episode_rows(str(path.relative_to(root)))
        arms = {(r["planner"], json.loads(r["setting"]).get("budget")) for r in rows}
        for planner, budget in sorted(arms, key=str):
            arm = planner if budget is None else f"{planner}@budget={budget}"
            name = "ppo" if planner.startswith("ppo_") else planner
            out[(name, budget)] = arm_stats(rows, arm)
    return out


def arm_stats(rows: list[dict], arm: str) -> dict:
    """``{n, mean, lo, hi, sims}`` of one arm's episodes: the mean discounted return with its 95 % t-interval, and the
    mean simulations per decision (``arm``: ``planner`` or ``planner@key=value``, as :func:`arm_returns`)."""
    ret = np.array(list(arm_returns(rows, arm).values()))
    sims = np.array(list(arm_returns(rows, arm, "simulations").values()))
    mean, lo, hi = t_interval(ret)
    return {"n": len(ret), "mean": mean, "lo": lo, "hi": hi, "sims": float(sims.mean())}


def _means(got: dict, planner: str, budgets) -> str:
    cells = [f"{got[(planner, b)]['mean']:.1f}" if (planner, b) in got else "-" for b in budgets]
    return "-" if all(c == "-" for c in cells) else " / ".join(cells)


def _interval(got: dict, planner: str) -> str:
    r = got.get((planner, None))
    return "-" if r is None else f"{r['mean']:.1f} [{r['lo']:.1f}, {r['hi']:.1f}]"


def _equal_time(got: dict) -> str:
    timed = {p: (b, r) for (p, b), r in got.items() if isinstance(b, float)}
    if "pomcp_time" not in timed or "pomcp_python_time" not in timed:
        return "-"
    (b, c), (_, p) = timed["pomcp_time"], timed["pomcp_python_time"]
    return f"{b:g} s: {c['mean']:.1f} ({c['sims']:,.0f} sims) vs {p['mean']:.1f} ({p['sims']:,.0f} sims)"


def render_scoreboard(root: Path = REPO_ROOT) -> str:
    """The scoreboard beside the published values, markers included: per problem, the episodes of its
    ``experiment=scoreboard_<domain>`` runs, with the cells they lack filled from the scoreboard runner's older
    summaries (mean and interval only; the note names those problems), and the 1 s per step episodes above."""
    lines = [
        SCORE_BEGIN,
        "",
        (
            "| problem | POMCP 100 / 1,000 / 10,000 sims | POMCP equal time: compiled vs Python | POMCP as published, "
            "1 s per step | guided (trained net) 100 / 1,000 sims | PPO (torchrl) | exact | random | published |"
        ),
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    from_summaries = []  # problems with a cell from the older summaries: a row the harness has not re-run yet
    for problem, (domain, folder, published) in SCOREBOARD.items():
        older, got = _from_summaries(root, domain), _from_episodes(root, domain) or {}
        older = {k: v for k, v in older.items() if k[0] in _SHOWN_IN_CELLS}
        if any(k not in got for k in older):
            from_summaries.append(problem)
        got = {**older, **got}
        one_s = row_of(root, folder) if folder else None
        cells = [
            _means(got, "pomcp", (100, 1000, 10000)),
            _equal_time(got),
            "-" if one_s is None else f"{one_s['mean']:.2f} [{one_s['lo']:.2f}, {one_s['hi']:.2f}] ({one_s['n']})",
            _means(got, "pomcp_guided", (100, 1000)),
            _interval(got, "ppo"),
            _interval(got, "exact"),
            _interval(got, "random"),
            published,
        ]
        lines.append(f"| {problem} | " + " | ".join(cells) + " |")
    older = (
        ""
        if not from_summaries
        else (
            f" Cells of {', '.join(from_summaries)} that the harness has not re-run yet (the equal-time column, which "
            "waits for a quiet machine, and any row without episodes): the scoreboard runner's older summaries "
            "`results/standard_problems/scoreboard_<domain>_<group>.json` (each row's mean and interval; their "
            "episodes were not kept; every row: `python -m hybridsa.experiments.scoreboard --table`)."
        )
    )
    lines += [
        "",
        "Ours: the committed episodes of `python eval/evaluate.py experiment=scoreboard_<domain>` under "
        f"`{SCOREBOARD_RUNS}/<domain>/` (seeds 0 .. n − 1 for every row, 95 % t-intervals) and, for 1 s per step, "
        "the episodes of `results/standard_problems/published_1s/` (episodes in parentheses)." + older + " " + SOURCES,
        "",
        SCORE_END,
    ]
    return "\n".join(lines) + "\n"


def section(text: str, begin: str = BEGIN, end: str = END) -> str:
    i, j = text.find(begin), text.find(end)
    if i < 0 or j < i:
        raise ValueError(f"no {begin} ... {end} section")
    return text[i : j + len(end)] + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help=f"replace the sections of {DOC} and {README}")
    args = ap.parse_args(argv)
    doc, readme = REPO_ROOT / DOC, REPO_ROOT / README
    text = doc.read_text()
    sections = (
        (render, BEGIN, END),
        (render_guided, GUIDED_BEGIN, GUIDED_END),
        (render_scoreboard, SCORE_BEGIN, SCORE_END),
    )
    for render_section, begin, end in sections:
        new = render_section()
        text = text.replace(section(text, begin, end).rstrip("\n"), new.rstrip("\n"))
        print(new, end="")
    readme_text = readme.read_text()  # the README carries the 1 s per step table too
    readme_text = readme_text.replace(section(readme_text).rstrip("\n"), render().rstrip("\n"))
    if args.write:
        doc.write_text(text)
        readme.write_text(readme_text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
