"""The results files of an eval run: ``episodes.csv`` (append-only, resumable) and ``summary.json``.

Rows are appended one episode at a time and flushed to disk, so a killed run loses at most
the episode in flight; a torn last line (the process died mid-write) is detected and dropped
on resume.  ``summary.json`` is written atomically (temporary file + rename), with the mode a plain
``open()`` would give (0644 under the usual umask), like ``episodes.csv``.

Duplicated episodes (the same domain, planner, setting and seed twice, as two runs writing into one
directory before run directories were locked left them) are dropped on load with a warning, so that
no summary counts an episode twice; see :class:`EpisodesFile`.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import tempfile
import warnings
from collections import defaultdict
from collections.abc import Iterable
from pathlib import Path

import numpy as np

from hybridsa.experiments.equivalence import t_interval
from hybridsa.experiments.labels import canonical_label

_COLUMNS_V1 = [
    "experiment",
    "domain",
    "planner",
    "belief",
    "setting",
    "seed",
    "return",
    "steps",
    "failed",
    "mean_decision_seconds",
    "simulations",
]
# Added columns: the search back end, the real belief's particle events, the time split of a decision.
_ADDED = {
    "engine": "python",
    "reinvigorations": "0",
    "deprivations": "0",
    "update_seconds": "nan",
    "sampling_seconds": "nan",
}
COLUMNS = _COLUMNS_V1 + list(_ADDED)
#: Wall-time columns: they differ between any two runs of the same episode.
TIME_COLUMNS = ("mean_decision_seconds", "update_seconds", "sampling_seconds")
# Files written before the added columns existed: every search then ran on the Python engine and
# the time split was not recorded (nan).


def setting_json(setting: dict) -> str:
    """Canonical JSON of the swept values (sorted keys), used as part of the resume key."""
    return json.dumps(setting, sort_keys=True, separators=(",", ":"))


def episode_key(planner: str, setting: dict | str, seed: int) -> tuple[str, str, int]:
    return planner, setting if isinstance(setting, str) else setting_json(setting), int(seed)


def row_key(row: dict) -> tuple[str, str, str, int]:
    """The identity of an episode row: (domain, planner, setting, seed); no two rows of one file share it."""
    return (row["domain"], *episode_key(row["planner"], row["setting"], row["seed"]))


#: Columns two copies of one episode agree in when its budget is in simulations (episodes are then
#: deterministic in their seed): everything but wall time.
_RESULT_COLUMNS = [c for c in COLUMNS if c not in TIME_COLUMNS]


class EpisodesFile:
    """Append-only ``episodes.csv`` with resume.

    Duplicated rows in an existing file (one episode written twice, e.g. by two concurrent runs) are
    de-duplicated, keeping the first, with a warning, rather than refused: the directory's config
    fingerprint makes every copy an episode of the same config on the same seed (the same episode, or
    with seconds budgets one as valid as the other), so keeping one loses no evidence, while refusing
    would only make the user edit the file by hand. The file itself is left as it is (nothing
    written is lost); ``duplicates`` counts the rows dropped.

    Args:
        path: the CSV path; created with a header if missing.

    Raises:
        ValueError: a foreign header or a malformed row.
    """

    def __init__(self, path: str | os.PathLike):
        self.path = Path(path)
        self.rows: list[dict] = []
        self.duplicates = 0
        if self.path.exists():
            self._load()
        else:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            with open(self.path, "w", newline="") as f:
                csv.writer(f).writerow(COLUMNS)
        self.done = {episode_key(r["planner"], r["setting"], r["seed"]) for r in self.rows}
        self._keys = {row_key(r) for r in self.rows}

    def _load(self) -> None:
        text = self.path.read_text()
        if text.startswith(",".join(_COLUMNS_V1) + "\n"):
            text = self._migrate_v1(text)
        if not text.startswith(",".join(COLUMNS)):
            raise ValueError(f"{self.path} is not an episodes.csv of this version (header differs)")
        complete = text if text.endswith("\n") else text[: text.rfind("\n") + 1]
        if complete != text:  # a torn last row from a killed run: drop it on disk too
            self._rewrite(complete)
        seen: dict[tuple, dict] = {}
        differing = 0
        for row in csv.DictReader(io.StringIO(complete)):
            if None in row.values() or len(row) != len(COLUMNS):
                raise ValueError(f"{self.path} has a malformed row: {row}")
            typed = _typed(row)
            first = seen.setdefault(row_key(typed), typed)
            if first is typed:
                self.rows.append(typed)
                continue
            self.duplicates += 1
            differing += any(first[c] != typed[c] and not _both_nan(first[c], typed[c]) for c in _RESULT_COLUMNS)
        if self.duplicates:
            note = (
                (
                    f"; {differing} of them differ in results (seconds budgets make an episode depend on the "
                    "machine's load)"
                )
                if differing
                else ""
            )
            warnings.warn(
                f"{self.path} holds {self.duplicates} duplicated episode rows (an episode's domain, planner, "
                f"setting and seed again); the first copy of each is used, so no episode is counted "
                f"twice{note}",
                stacklevel=3,
            )

    def _rewrite(self, text: str) -> None:
        atomic_write_text(self.path, text)

    def _migrate_v1(self, text: str) -> str:
        """Add the new columns to a file of the previous version (engine "python", counts 0, times nan),
        atomically on disk."""
        complete = text if text.endswith("\n") else text[: text.rfind("\n") + 1]
        buf = io.StringIO()
        w = csv.writer(buf)
        w.writerow(COLUMNS)
        for row in csv.DictReader(io.StringIO(complete)):
            w.writerow([*(row[c] for c in _COLUMNS_V1), *_ADDED.values()])
        self._rewrite(buf.getvalue())
        return buf.getvalue()

    def append(self, row: dict) -> None:
        """Append one finished episode and flush it to disk.

        Raises:
            ValueError: the row lacks columns, or its episode is in the file already (it would count twice).
        """
        missing = set(COLUMNS) - set(row)
        if missing:
            raise ValueError(f"episode row lacks columns {sorted(missing)}")
        key = row_key(row)
        if key in self._keys:
            raise ValueError(f"episode {key} is in {self.path} already")
        buf = io.StringIO()
        csv.writer(buf).writerow([row[c] for c in COLUMNS])
        with open(self.path, "a", newline="") as f:
            f.write(buf.getvalue())
            f.flush()
            os.fsync(f.fileno())
        typed = _typed({c: str(row[c]) for c in COLUMNS})
        self.rows.append(typed)
        self.done.add(episode_key(typed["planner"], typed["setting"], typed["seed"]))
        self._keys.add(key)


def _both_nan(a, b) -> bool:
    return isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b)


def _typed(row: dict) -> dict:
    out = dict(row)
    out["planner"] = canonical_label(row["planner"])  # a label renamed since the file was written
    out["seed"] = int(row["seed"])
    out["steps"] = int(row["steps"])
    out["return"] = float(row["return"])
    out["failed"] = row["failed"] in ("True", "true", "1")
    out["mean_decision_seconds"] = float(row["mean_decision_seconds"])
    out["simulations"] = float(row["simulations"])
    out["reinvigorations"] = int(row["reinvigorations"])
    out["deprivations"] = int(row["deprivations"])
    out["update_seconds"] = float(row["update_seconds"])
    out["sampling_seconds"] = float(row["sampling_seconds"])
    return out


def _umask() -> int:
    """The process's umask, read without changing it where Linux shows it (``os.umask`` sets it, racing threads)."""
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except OSError:
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def plain_open_mode(path: Path) -> int:
    """The permission bits ``open(path, "w")`` would leave: the existing file's, else 0666 less the umask."""
    try:
        return path.stat().st_mode & 0o7777
    except FileNotFoundError:
        return 0o666 & ~_umask()


def atomic_write_text(path: str | os.PathLike, text: str) -> None:
    """Write ``text`` to ``path`` so that readers see the old or the new file, never a torn one.

    The file gets the mode a plain ``open()`` would give it (:func:`plain_open_mode`): ``mkstemp`` creates
    its temporary file 0600, which would make results unreadable to the group when renamed into place.
    """
    path = Path(path)
    mode = plain_open_mode(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name + ".", suffix=".tmp")
    try:
        os.fchmod(fd, mode)
        with os.fdopen(fd, "w") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def summarise(rows: Iterable[dict], experiment: str) -> dict:
    """Group episodes by (domain, planner, setting) into the summary.json structure of docs/design.md ("Runs and their files").

    Rows carry ``domain`` besides those keys, so that a sweep over domains merges cleanly.

    Raises:
        ValueError: two rows of the same episode (domain, planner, setting, seed): n would count it twice.
            :class:`EpisodesFile` drops such duplicates on load, so this guards other callers.
    """
    groups: dict[tuple[str, str, str], list[dict]] = defaultdict(list)
    seen: set[tuple] = set()
    for r in rows:
        key = row_key(r)
        if key in seen:
            raise ValueError(f"episode {key} appears twice; a summary would count it twice")
        seen.add(key)
        groups[(r["domain"], r["planner"], r["setting"])].append(r)
    out = []
    for (domain, planner, setting), rs in sorted(groups.items()):
        rs.sort(key=lambda r: r["seed"])  # the same numbers whatever order episodes finished in
        ret = np.array([r["return"] for r in rs], dtype=float)
        n = len(ret)
        mean, ci_low, ci_high = t_interval(ret)
        sem = float(ret.std(ddof=1) / math.sqrt(n)) if n > 1 else float("nan")
        out.append(
            {
                "domain": domain,
                "planner": planner,
                "setting": json.loads(setting),
                "n": n,
                "mean": mean,
                "sem": sem,
                "ci95_low": ci_low,
                "ci95_high": ci_high,
                "failure_rate": float(np.mean([r["failed"] for r in rs])),
                "mean_decision_seconds": float(np.mean([r["mean_decision_seconds"] for r in rs])),
                "simulations_per_decision": float(np.mean([r["simulations"] for r in rs])),
                # the time split of a decision: search (planning wall time, root sampling included),
                # root sampling alone, and the real belief update that follows it
                "update_seconds_per_decision": float(np.mean([r.get("update_seconds", math.nan) for r in rs])),
                "sampling_seconds_per_decision": float(np.mean([r.get("sampling_seconds", math.nan) for r in rs])),
                "reinvigorations": int(sum(r.get("reinvigorations", 0) for r in rs)),
                "deprivations": int(sum(r.get("deprivations", 0) for r in rs)),
                "engines": sorted({r.get("engine", "python") for r in rs}),
            }
        )
    return {"experiment": experiment, "rows": out}


def add_regret(
    summary: dict, references: list[dict], rows: Iterable[dict] | None = None, exact_planner: str = "exact"
) -> None:
    """Attach the exact optimum and regrets to every summary row of its (domain, setting).

    * ``regret`` = V* - mean return, its interval mirrored from the return's;
    * ``paired_regret`` (when the exact planner ran on the same seeds): the mean of
      ``return_exact(seed) - return(seed)`` with its own t-interval.  Both estimate the same
      quantity; the paired one cancels the worlds' luck that the two runs share.

    Args:
        summary: from :func:`summarise`; modified in place.
        references: ``[{"domain", "setting", "value", "entries"}]`` (V* per setting).
        rows: the episode rows (for the paired regret).
    """
    summary["reference"] = references
    rows = list(rows or [])

    def own(setting: dict) -> dict:
        return {k: v for k, v in setting.items() if k != "budget"}

    exact = {
        (r["domain"], setting_json(own(json.loads(r["setting"]))), r["seed"]): r["return"]
        for r in rows
        if r["planner"] == exact_planner
    }
    for row in summary["rows"]:
        base = own(row["setting"])
        ref = next(
            (
                r["value"]
                for r in references
                if r["setting"] == base and r.get("domain", row["domain"]) == row["domain"]
            ),
            None,
        )
        if ref is None:
            continue
        row["reference_value"] = ref
        row["regret"] = ref - row["mean"]
        row["regret_ci95_low"] = ref - row["ci95_high"]
        row["regret_ci95_high"] = ref - row["ci95_low"]
        mine = setting_json(row["setting"])
        diffs = [
            exact[k] - r["return"]
            for r in sorted(rows, key=lambda r: r["seed"])  # order-free sums
            if r["planner"] == row["planner"]
            and r["domain"] == row["domain"]
            and r["setting"] == mine
            and (k := (r["domain"], setting_json(base), r["seed"])) in exact
        ]
        if diffs and row["planner"] != exact_planner:
            m, lo, hi = t_interval(np.array(diffs))
            row.update(paired_regret=m, paired_regret_ci95_low=lo, paired_regret_ci95_high=hi, paired_n=len(diffs))


def write_summary(path: str | os.PathLike, summary: dict) -> None:
    atomic_write_text(path, json.dumps(summary, indent=2, allow_nan=True) + "\n")
