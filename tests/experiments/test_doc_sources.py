"""Every repository file the README and the docs cite as a source exists in the repository.

A number in the prose is only re-checkable if the file it names is committed: this reads every path the manual
cites (in backticks or as a link target, under the repository's top folders, with a file suffix) and fails on one
that git does not track.  Placeholders (RUN, DOMAIN, ...) and globs are skipped; so are the few paths that name a
file outside this repository or one the reader creates, listed in ``NOT_OURS`` with the reason.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path, PurePosixPath

import pytest

ROOT = Path(__file__).resolve().parents[2]
CITED = re.compile(r"(?:`|\()((?:docs|results|benchmarks|conf|hybridsa|eval|train|tests|scripts)/[A-Za-z0-9_./\-]+)")
SUFFIX = re.compile(r"\.(json|csv|gz|txt|md|png|pt|yaml|py|pomdp|jl|sh)$")
PLACEHOLDERS = ("RUN", "DOMAIN", "CKPT", "<", "*", "NAME", "FILE", "TRAIN", "{")
#: cited paths that are not files of this repository, and why
NOT_OURS = {
    "scripts/solver_rocksample.jl": "a file of sisl/BetaZero.jl, named as the source of a reference value",
    "conf/domain/helper.yaml": "the config a reader writes when following docs/adding_a_domain.md",
}


def _tracked() -> set[str] | None:
    try:
        out = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    return set(out.split())


def cited_paths(text: str) -> list[str]:
    """The repository paths a markdown text cites, in order (placeholders and globs left out)."""
    out = []
    for m in CITED.finditer(text):
        path = m.group(1).rstrip(".,:;)")
        if SUFFIX.search(path) and not any(p in path for p in PLACEHOLDERS):
            out.append(path)
    return out


def test_cited_paths_are_read_as_written():
    text = "see `docs/ch5/x/episodes.csv.gz`, ([table](docs/ch5.md)) and `RUN/episodes.csv` or `conf/experiment/ch4_*`."
    assert cited_paths(text) == ["docs/ch5/x/episodes.csv.gz", "docs/ch5.md"]


def test_every_file_the_manual_cites_is_committed():
    tracked = _tracked()
    if tracked is None:
        pytest.skip("not a git checkout")
    pages = (
        ["README.md", "benchmarks/README.md"]
        + sorted(f for f in tracked if f.startswith("results/") and f.endswith(".md"))
        + sorted(f for f in tracked if f.startswith("docs/") and f.endswith(".md"))
    )
    folders = {str(q) for t in tracked for q in PurePosixPath(t).parents}
    missing = [
        f"{page}: {path}"
        for page in pages
        if (ROOT / page).is_file()
        for path in cited_paths((ROOT / page).read_text())
        if path not in tracked and path not in folders and path not in NOT_OURS
    ]
    assert not missing, "cited but not committed:\n" + "\n".join(missing)


def test_benchmarks_readme_lists_every_script():
    """benchmarks/README.md is the index of benchmarks/: a script it does not list is one a newcomer cannot find."""
    readme = (ROOT / "benchmarks" / "README.md").read_text()
    scripts = sorted(p for p in (ROOT / "benchmarks").glob("*/*.py") if p.name != "__init__.py")
    missing = [str(p.relative_to(ROOT)) for p in scripts if f"`{p.name}`" not in readme]
    assert scripts and not missing, f"benchmarks/README.md does not list {missing}"
