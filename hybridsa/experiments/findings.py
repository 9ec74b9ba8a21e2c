"""The README findings table, rendered from committed summary files (``docs/findings.yaml``).

Each row of ``docs/findings.yaml`` names the committed files its numbers come from, the command
that produced them, a text template for the "ours" cell and the claims it tests.  Numbers are
pulled from the files at render time, so the table cannot drift from the data, and the
"reproduced?" verdict is computed from the paired intervals by one rule (the ``rule`` text of the
YAML, rendered above the table):

* a claim ``better`` ("A beats B") holds at a point if the 95 % interval of A − B lies above 0,
  is contradicted if it lies below 0, and is not shown otherwise;
* a claim ``equal`` ("A matches B") holds at a point if a TOST equivalence test with the stated
  margin passes (:mod:`hybridsa.experiments.equivalence`), is contradicted if the 95 % interval
  excludes 0, and is not shown otherwise (including when no interval or no n was recorded);
* a claim ``noninferior`` ("A is no worse than B by more than the margin Δ") holds at a point if
  the one-sided test of ``H0: A − B ≤ −Δ`` at 5 % rejects (the lower half of the TOST: the 90 %
  interval's lower end above −Δ), is contradicted if the 95 % interval lies below −Δ, and is not
  shown otherwise;
* a finding is **yes** if it holds at every point, **partly** at some, **no** if it holds at none
  and is contradicted at one, else **not shown**; a row combines its findings the same way.

Value specs (``values:`` of a row), all paths relative to the repository root:

* ``{json: PATH, key: a.b.0}``: a scalar or a list of points (dicts with x, mean, lo, hi, n); a key
  with dots in a name is given as a list (``key: [a, "0.4"]``);
* ``{json: PATH, list: rows, where: {planner: p, setting: {n_t: 3}}, field: mean}``: one element
  of a list of records, chosen by a nested subset match;
* ``{concat: [SPEC, SPEC, ...]}``: the points of several specs, ordered by x if every x is a number;
* ``{episodes: PATH, paired: [A, B], x: LABEL}``: the paired difference return(A) − return(B) over the seeds both
  arms ran, with its 95 % t-interval, computed from the committed per-episode file (``episodes.csv`` or
  ``episodes.csv.gz``) by :func:`hybridsa.experiments.paired.paired`, the one computation every paired interval
  uses; A and B are ``planner`` or ``planner@key=value,...``.  One point, x = LABEL (default ``all``); with
  ``by: KEY`` instead, one point per value of the swept setting KEY (``x_in: [...]`` keeps those x only); a ``*`` in
  B's planner name
  (``bamcp_g_thesis_M*``) gives one point per matching planner, x = what the ``*`` stands for (a number where it
  is one);
  ``scale: C`` multiplies the difference and its interval by C (``0.25``: per robot of a 4-robot episode's total);
* ``{episodes: PATH, mean: A, column: COL}``: arm A's mean of column COL (default ``return``; ``failed`` counts as
  0/1, so its mean is the failure rate), times ``scale`` if given;
* ``{count: [NAME, ...], where: all|above|below}``: the number of points of other values of the row (all of them,
  or those whose 95 % interval lies above or below 0), for a note that counts instead of stating a number.
* ``{episodes: PATH, headroom: [HI, LO], share: 0.02}``: a margin that is a share of the headroom,
  share × |mean return(HI) − mean return(LO)| over their common seeds (issue: "2 % of the headroom, not of
  |return|").

A ``noninferior`` or ``equal`` finding may name ``control: POINTS`` (one point: the same control for every x): for
each x, a comparison that must fail against the same margin (pure search at the small budget against the large
one).  Where the control passes too, the margin cannot
separate the budgets, and the point is **cannot tell** (counted as not shown).

The README section between ``<!-- findings:begin -->`` and ``<!-- findings:end -->`` is the output
of :func:`render`; ``eval/findings_table.py --check`` fails when it differs.
"""

from __future__ import annotations

import csv
import fnmatch
import gzip
import io
import json
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from hybridsa.experiments.equivalence import sem_from_ci, tost
from hybridsa.experiments.labels import canonical_label
from hybridsa.experiments.paired import arm_returns, paired

BEGIN, END = "<!-- findings:begin -->", "<!-- findings:end -->"
MINUS = "\u2212"


class Num(float):
    """A float whose format uses the typographic minus (−), as the docs do."""

    def __format__(self, spec: str) -> str:
        return format(float(self), spec).replace("-", MINUS)

    @property
    def abs(self) -> Num:
        """``{v.abs:.1f}`` in a template: the magnitude."""
        return Num(abs(float(self)))


@dataclass(frozen=True)
class Point:
    """One paired comparison: mean difference and its 95 % interval (None: not recorded)."""

    x: object
    mean: float | None
    lo: float | None
    hi: float | None
    n: int | None = None
    unpaired: bool = False

    @property
    def hw(self) -> Num | None:
        """Half-width of the interval (``{p.hw:.1f}`` in a template); None if not recorded."""
        return None if self.lo is None else Num((self.hi - self.lo) / 2)

    def __format__(self, spec: str) -> str:
        spec = spec or ".2f"
        sign = spec if spec.startswith("+") else "+" + spec
        if self.mean is None:
            return "not recorded"
        if self.lo is None:
            return f"{Num(self.mean):{sign}} (no interval)"
        return f"{Num(self.mean):{sign}} [{Num(self.lo):{sign}}, {Num(self.hi):{sign}}]"


class Points(list):
    """Points, indexable by position or by their ``x`` (``{p[3]}`` in a template is x == 3 if any)."""

    def __getitem__(self, key):
        if isinstance(key, (int, str)):
            for p in self:
                if str(p.x) == str(key):
                    return p
            if isinstance(key, str):
                raise KeyError(f"no point with x = {key!r} (have {[p.x for p in self]})")
        return list.__getitem__(self, key)

    def __format__(self, spec: str) -> str:
        return "; ".join(f"{p.x}: {p:{spec}}" for p in self)

    @property
    def min(self) -> Num:
        """The smallest recorded mean difference (``{p.min:+.2f}`` in a template)."""
        return Num(min(p.mean for p in self if p.mean is not None))

    @property
    def max(self) -> Num:
        """The largest recorded mean difference."""
        return Num(max(p.mean for p in self if p.mean is not None))


def _as_points(items) -> Points:
    return Points(
        Point(d.get("x"), d.get("mean"), d.get("lo"), d.get("hi"), d.get("n"), bool(d.get("unpaired", False)))
        for d in items
    )


def _dig(obj, dotted: str | None):
    if not dotted:
        return obj
    for part in dotted if isinstance(dotted, list) else str(dotted).split("."):
        obj = obj[int(part)] if isinstance(obj, list) else obj[part]
    return obj


def _matches(record, pattern) -> bool:
    if isinstance(pattern, dict):
        return isinstance(record, dict) and all(k in record and _matches(record[k], v) for k, v in pattern.items())
    return record == pattern


class Sources:
    """Loads and caches the committed files a table reads, relative to ``root``."""

    def __init__(self, root: Path):
        self.root, self._cache = Path(root), {}

    def text(self, path: str) -> str:
        if path not in self._cache:
            self._cache[path] = (self.root / path).read_text()
        return self._cache[path]

    def value(self, spec: dict):
        """Resolve one value spec (module docstring) to a :class:`Num`, :class:`Points` or string."""
        if "concat" in spec:  # points from several files, ordered by x where every x is a number
            pts = Points(p for part in spec["concat"] for p in self.value(part))
            if all(isinstance(p.x, (int, float)) for p in pts):
                pts.sort(key=lambda p: p.x)
            return pts
        if "json" in spec:
            data = json.loads(self.text(spec["json"]))
            if "where" in spec:
                items = [r for r in _dig(data, spec.get("list")) if _matches(r, spec["where"])]
                if len(items) != 1:
                    raise KeyError(f"{spec['json']}: {len(items)} records match {spec['where']}")
                out = _dig(items[0], spec.get("field"))
            else:
                out = _dig(data, spec.get("key"))
        elif "md" in spec:  # markdown tables are outputs only (the audit: a table read back rounded its numbers)
            raise ValueError(f"{spec['md']}: a markdown table is not a source; read the episodes or a JSON record")
        elif "episodes" in spec:
            return self._episodes_value(spec)
        else:
            raise ValueError(f"a value spec needs 'json' or 'episodes': {spec}")
        if isinstance(out, list) and out and isinstance(out[0], dict):
            return _as_points(out)
        if isinstance(out, (int, float)) and not isinstance(out, bool):
            return Num(out * spec.get("scale", 1.0))
        return out

    def episode_rows(self, path: str) -> list[dict]:
        """The rows of a committed episodes file (``.csv`` or ``.csv.gz``), as dicts, cached."""
        key = ("episodes", path)
        if key not in self._cache:
            raw = (self.root / path).read_bytes()
            text = gzip.decompress(raw).decode() if path.endswith(".gz") else raw.decode()
            rows = list(csv.DictReader(io.StringIO(text)))
            for r in rows:  # a label renamed since the file was written reads under its new name
                r["planner"] = canonical_label(r["planner"])
            self._cache[key] = rows
        return self._cache[key]

    def _episodes_value(self, spec: dict):
        rows = self.episode_rows(spec["episodes"])
        if "paired" in spec:
            a, b = spec["paired"]
            if "*" in b:  # one point per planner the pattern matches, x = what the * stands for
                return self._paired_each(rows, spec)
            pts = paired(rows, a, b, spec.get("by"))
            if "x_in" in spec:  # the points a claim is about (the seed's claimed settings), by x
                keep = {str(x) for x in spec["x_in"]}
                pts = [p for p in pts if str(p["x"]) in keep]
            if not pts:
                raise KeyError(f"{spec['episodes']}: no seeds common to {a} and {b}")
            if all(isinstance(p["x"], (int, float)) for p in pts):  # paired() orders x as text: 1, 10, 2
                pts.sort(key=lambda p: p["x"])
            if "by" not in spec:
                pts[0]["x"] = spec.get("x", "all")
            if "scale" in spec:  # a per-unit difference (per robot: the episode's total over its robots)
                c = float(spec["scale"])
                if c <= 0:
                    raise ValueError(f"{spec['episodes']}: scale must be > 0 (it keeps lo below hi), got {c}")
                pts = [p | {"mean": c * p["mean"], "lo": c * p["lo"], "hi": c * p["hi"]} for p in pts]
            return _as_points(pts)
        if "mean" in spec:
            mean = float(np.mean(list(arm_returns(rows, spec["mean"], spec.get("column", "return")).values())))
            return Num(float(spec.get("scale", 1.0)) * mean)
        if "headroom" in spec:
            hi, lo = (arm_returns(rows, arm) for arm in spec["headroom"])
            seeds = sorted(set(hi) & set(lo))
            if len(seeds) < 2:
                raise KeyError(f"{spec['episodes']}: {len(seeds)} seeds common to {spec['headroom']}")
            gap = np.mean([hi[k] for k in seeds]) - np.mean([lo[k] for k in seeds])
            return Num(float(spec.get("share", 0.02)) * abs(float(gap)))
        raise ValueError(f"an episodes spec needs 'paired', 'mean' or 'headroom': {spec}")

    def _paired_each(self, rows: list[dict], spec: dict) -> Points:
        a, b = spec["paired"]
        planner, at, where = b.partition("@")
        head, _, tail = planner.partition("*")
        names = sorted({r["planner"] for r in rows if fnmatch.fnmatchcase(r["planner"], planner)})
        out = Points()
        for name in names:
            (p,) = paired(rows, a, name + at + where) or [None]
            if p is not None:
                x = name[len(head) : len(name) - len(tail)]
                out.append(Point(int(x) if x.isdigit() else x, p["mean"], p["lo"], p["hi"], p["n"]))
        if not out:
            raise KeyError(f"{spec['episodes']}: no planner matching {b} shares seeds with {a}")
        return Points(sorted(out, key=lambda p: (isinstance(p.x, str), p.x)))


def row_values(src: Sources, row: dict) -> dict:
    """A row's values: every spec resolved from its files, then the ``count`` specs over those points."""
    specs = row.get("values") or {}
    values = {name: src.value(vs) for name, vs in specs.items() if "count" not in vs}
    for name, vs in specs.items():
        if "count" in vs:
            values[name] = count_points(values, vs)
    return values


def count_points(values: dict, spec: dict) -> Num:
    """``{count: [NAME, ...], where: all|above|below}``: how many points of those values there are, or how many
    have a 95 % interval above (below) 0 (so that a row's note counts its points instead of stating a number)."""
    keep = {
        "all": lambda p: True,
        "above": lambda p: p.lo is not None and p.lo > 0,
        "below": lambda p: p.hi is not None and p.hi < 0,
    }[spec.get("where", "all")]
    return Num(sum(keep(p) for name in spec["count"] for p in values[name]))


def cited_files(value_specs: dict) -> list[str]:
    """The files a row's value specs read, in order of first use (the row's "numbers from" list)."""
    out: list[str] = []

    def walk(spec: dict) -> None:
        for part in spec.get("concat", []):
            walk(part)
        path = spec.get("json") or spec.get("episodes")
        if path and path not in out:
            out.append(path)

    for spec in value_specs.values():
        walk(spec)
    return out


def source_kind(path: str, spec: dict) -> str:
    """How a cited file's numbers can be re-checked: ``episodes`` (recomputed here from the per-episode file),
    ``benchmark`` (a committed benchmark output, regenerated by its command), ``derived`` (computed from committed
    episodes by the committed command ``spec["sources"]["derived"]`` gives), ``reference`` (published values the row
    compares with, such as the thesis's own numbers, quoted with their place: no run of ours) or ``transcribed`` (the
    raw episodes of a run of ours are not in the repository: ``spec["sources"]["transcribed"]`` says why).  Raises
    ValueError for an unclassified file, so that a new row must say which."""
    sources = spec.get("sources") or {}
    if re.search(r"episodes[^/]*\.csv(\.gz)?$", path):
        return "episodes"
    if path.startswith("benchmarks/results/"):
        return "benchmark"
    for kind in ("derived", "reference", "transcribed"):
        if path in (sources.get(kind) or {}):
            return kind
    raise ValueError(
        f"{path}: a findings row cites it, but docs/findings.yaml's sources do not say whether it is derived from "
        "committed episodes (sources.derived: the command), published reference values (sources.reference: where "
        "from) or transcribed (sources.transcribed: why)"
    )


def data_cell(row: dict, spec: dict) -> str:
    """The table's "data" cell: "recomputable" when every number of ours is recomputable from committed files (published
    reference values are quoted, not ours), else what is transcribed."""
    kinds = {f: source_kind(f, spec) for f in cited_files(row.get("values") or {})}
    transcribed = [f for f, k in kinds.items() if k == "transcribed"]
    if not transcribed:
        return "recomputable"
    return "in part transcribed, not recomputable" if len(transcribed) < len(kinds) else "transcribed, not recomputable"


# ----- the rule -----

YES, PARTLY, NO, NOT_SHOWN = "yes", "partly", "no", "not shown"


def point_verdict(claim: str, p: Point, margin: float | None = None) -> tuple[str, str]:
    """``('yes'|'against'|'not shown', detail)`` for one point of a ``better`` or ``equal`` claim."""
    if p.lo is None or p.hi is None:
        return NOT_SHOWN, "no paired interval recorded"
    excludes_zero = p.lo > 0 or p.hi < 0
    if claim == "better":
        if p.lo > 0:
            return YES, ""
        return ("against", "interval below 0") if p.hi < 0 else (NOT_SHOWN, "interval contains 0")
    if claim not in ("equal", "noninferior"):
        raise ValueError(f"claim must be 'better', 'equal' or 'noninferior', got {claim!r}")
    if margin is None:
        raise ValueError(f"an {claim!r} claim needs a margin")
    if claim == "noninferior":
        if p.n is None:
            return ("against", "interval below -margin") if p.hi < -margin else (NOT_SHOWN, "n not recorded")
        r = tost(mean=p.mean, sem=sem_from_ci(p.lo, p.hi, p.n), n=p.n, margin=margin)
        detail = "one-sided p < 0.001" if r.p_lower < 0.001 else f"one-sided p = {r.p_lower:.2g}"
        if r.p_lower < r.alpha:
            return YES, detail
        return ("against", detail + ", interval below -margin") if p.hi < -margin else (NOT_SHOWN, detail)
    if p.n is None:
        return ("against", "interval excludes 0") if excludes_zero else (NOT_SHOWN, "n not recorded: no TOST")
    r = tost(mean=p.mean, sem=sem_from_ci(p.lo, p.hi, p.n), n=p.n, margin=margin)
    detail = "TOST p < 0.001" if r.p < 0.001 else f"TOST p = {r.p:.2g}"
    if r.equivalent:
        return YES, detail
    return ("against", detail + ", interval excludes 0") if excludes_zero else (NOT_SHOWN, detail)


def combine(labels: list[str]) -> str:
    """The rule's combination of point (or finding) verdicts into one."""
    if labels and all(v == YES for v in labels):
        return YES
    if any(v in (YES, PARTLY) for v in labels):
        return PARTLY
    if any(v in ("against", NO) for v in labels):
        return NO
    return NOT_SHOWN


def finding_verdict(f: dict, values: dict) -> tuple[str, str]:
    """Verdict and a short account (``label: k/n points yes; ...``) of one finding of a row."""
    pts = values[f["points"]]
    margins = f.get("margins", {})
    controls = values[f["control"]] if "control" in f else None
    labels, notes = [], []
    for p in pts:
        margin = None
        if f["claim"] in ("equal", "noninferior"):
            m = margins.get(str(p.x), f.get("margin"))
            margin = float(values[m]) * f.get("margin_rel", 1.0) if isinstance(m, str) else m
            margin = abs(margin) if margin is not None else None
        v, detail = point_verdict(f["claim"], p, margin)
        # one control point "all" (a single comparison) stands for every x of the claim
        control = None if controls is None else controls[str(p.x) if len(controls) > 1 else 0]
        if control is not None and point_verdict(f["claim"], control, margin)[0] == YES:
            v, detail = NOT_SHOWN, f"cannot tell: the control passes the same margin ({detail})"
        labels.append(v)
        if f["claim"] in ("equal", "noninferior") and detail:
            notes.append(f"{p.x}: {detail}")
    k = sum(v == YES for v in labels)
    against = sum(v == "against" for v in labels)
    label = f.get("label", f["points"])
    if f["claim"] in ("equal", "noninferior") and f.get("margin") is not None and not margins:
        label += f" (TOST margin ±{Num(margin):.3g})"
    account = f"{label}: {k}/{len(labels)} yes"
    if against:
        account += f", {against} against"
    if notes:
        details = {d.split(": ", 1)[1] for d in notes}
        account += f" (every point: {details.pop()})" if len(details) == 1 else " (" + "; ".join(notes) + ")"
    return combine(labels), account


def row_verdict(row: dict, values: dict) -> str:
    v = row["verdict"]
    if "label" in v:  # a row outside the rule (a new measurement, a proof); says why in its text
        return f"**{v['label']}**" + (" — " + v["text"].format_map(values) if v.get("text") else "")
    results = [finding_verdict(f, values) for f in v["findings"]]
    verdict = combine([r[0] for r in results])
    text = f"**{verdict}** — " + "; ".join(r[1] for r in results)
    return text + (". " + v["note"].format_map(values) if v.get("note") else "")


# ----- rendering -----


def _cell(text: str) -> str:
    return " ".join(str(text).split()).replace("|", "\\|")


def render(root: str | Path | None = None, spec_path: str = "docs/findings.yaml") -> str:
    """The markdown of the README findings section, markers included.

    Args:
        root: repository root holding ``spec_path`` and every file it cites (default: this checkout).
        spec_path: the findings YAML, relative to ``root``.

    Returns:
        The section text, from ``BEGIN`` to ``END`` inclusive, ending in a newline.
    """
    root = Path(root) if root is not None else Path(__file__).resolve().parents[2]
    spec = yaml.safe_load((root / spec_path).read_text())
    src = Sources(root)
    lines = [BEGIN, "", _cell(spec["rule"]), ""]
    lines += [
        "| # | chapter | thesis finding | ours | reproduced? | data |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    refs = []
    for i, row in enumerate(spec["rows"], 1):
        values = row_values(src, row)
        ours = row["ours"].format_map(values)
        lines.append(
            f"| F{i} | {_cell(row['chapter'])} | {_cell(row['thesis'])} | {_cell(ours)} | "
            f"{_cell(row_verdict(row, values))} | {data_cell(row, spec)} |"
        )
        files = ", ".join(
            f"`{f}` ({source_kind(f, spec)}{_source_note(f, spec)})" for f in cited_files(row.get("values") or {})
        )
        refs.append(f"- **F{i}** ({row['id']}): numbers from {files}; command: `{_cell(row['command'])}`")
    lines += [
        "",
        (
            "Where each row's numbers come from (the table is generated from these files by "
            "`python eval/findings_table.py --write` from `docs/findings.yaml`; CI fails when it differs):"
        ),
        "",
    ]
    lines += refs
    lines += ["", END]
    return "\n".join(lines) + "\n"


def _source_note(path: str, spec: dict) -> str:
    kind = source_kind(path, spec)
    note = (
        (spec.get("sources") or {}).get(kind, {}).get(path) if kind in ("derived", "reference", "transcribed") else None
    )
    return f": {_cell(note)}" if note else ""


def _verdict_head(verdict: str) -> str:
    """The verdict's label, before its explanation (``**partly** — 5/7 yes ...`` -> ``**partly**``)."""
    return verdict.split(" — ", 1)[0].strip()


def render_summary(
    root: str | Path | None = None, spec_path: str = "docs/findings.yaml", details: str = "docs/findings.md"
) -> str:
    """The README's findings section, markers included: one line per finding (finding, verdict, link).

    The numbers, the rule and the sources of every row are in ``details`` (:func:`render_details`), generated from
    the same files.
    """
    root = Path(root) if root is not None else Path(__file__).resolve().parents[2]
    spec = yaml.safe_load((root / spec_path).read_text())
    src = Sources(root)
    lines = [
        BEGIN,
        "",
        (
            f"Verdicts by the one rule in [{details}]({details}), which also gives every number, its "
            "interval and its source files (both generated from `docs/findings.yaml` by "
            "`python eval/findings_table.py --write`; CI fails when either differs)."
        ),
        "",
        "| # | chapter | the thesis's finding | verdict | data | details |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for i, row in enumerate(spec["rows"], 1):
        values = row_values(src, row)
        chapter = re.sub(r"\s*\(\[docs\]\([^)]*\)\)", "", row["chapter"])
        lines.append(
            f"| F{i} | {_cell(chapter)} | {_cell(row['thesis'])} | {_verdict_head(row_verdict(row, values))} | "
            f"{data_cell(row, spec)} | [F{i}]({details}#f{i}) |"
        )
    lines += ["", END]
    return "\n".join(lines) + "\n"


def render_details(root: str | Path | None = None, spec_path: str = "docs/findings.yaml") -> str:
    """docs/findings.md: every finding with its numbers, intervals, verdict and sources (:func:`render`'s table)."""
    head = [
        "# The thesis's findings, checked",
        "",
        (
            "Generated by `python eval/findings_table.py --write` from `docs/findings.yaml` and the committed files "
            "each row cites; do not edit by hand (CI fails when it differs). The README shows one line per row."
        ),
        "",
    ]
    body = render(root, spec_path).splitlines()
    rows = []
    for line in body:  # an anchor per row, so the README's links land on it
        m = re.match(r"^\| F(\d+) \|", line)
        rows.append(
            line.replace(f"| F{m.group(1)} |", f'| <a id="f{m.group(1)}"></a>F{m.group(1)} |', 1) if m else line
        )
    text = "\n".join(head + [r for r in rows if r not in (BEGIN, END)][1:]).rstrip("\n") + "\n"
    # this page lives in docs/: its links are relative to it
    return text.replace("](docs/", "](").replace("](results/", "](../results/")


def readme_section(readme_text: str) -> str:
    """The current findings section of the README text, markers included."""
    i, j = readme_text.find(BEGIN), readme_text.find(END)
    if i < 0 or j < i:
        raise ValueError(f"README has no {BEGIN} ... {END} section")
    return readme_text[i : j + len(END)] + "\n"


def replace_section(readme_text: str, section: str) -> str:
    i, j = readme_text.find(BEGIN), readme_text.find(END)
    if i < 0 or j < i:
        raise ValueError(f"README has no {BEGIN} ... {END} section")
    rest = readme_text[j + len(END) :]
    return readme_text[:i] + section.rstrip("\n") + rest
