"""The repository around the package, for the analysis tools and the scripts under benchmarks/.

An editable install (the README's set-up command) keeps conf/, docs/ and benchmarks/ beside the package, so
these paths are absolute and a script finds them from any working directory and from any folder of benchmarks/
(no path computed from the script's own file, no ``sys.path`` edit).
"""

from __future__ import annotations

import subprocess

from hybridsa.runs.schema import REPO_ROOT

__all__ = ["BENCHMARK_RESULTS", "CONF_DIR", "REPO_ROOT", "STANDARD_PROBLEMS", "code_version", "load_problem"]

#: the Hydra configs (conf/eval.yaml, conf/domain/, conf/planner/, ...)
CONF_DIR = REPO_ROOT / "conf"
#: where the scripts under benchmarks/ write their committed results
BENCHMARK_RESULTS = REPO_ROOT / "benchmarks" / "results"
#: the scoreboard's summaries and its PPO and guided checkpoints (hybridsa.experiments.scoreboard)
STANDARD_PROBLEMS = REPO_ROOT / "results" / "standard_problems"


def load_problem(domain: str):
    """The problem of ``conf/domain/<domain>.yaml``, composed as an eval run would (the Tiger experiment's
    defaults otherwise). Call :func:`hybridsa.experiments.config.register_configs` first."""
    from hydra import compose, initialize_config_dir
    from hydra.utils import instantiate

    with initialize_config_dir(version_base="1.3", config_dir=str(CONF_DIR)):
        cfg = compose("eval", overrides=[f"domain={domain}", "experiment=tiger", f"domain={domain}"])
    return instantiate(cfg.domain.factory)


def code_version() -> str:
    """``git rev-parse --short HEAD`` of the repository, with " + uncommitted changes" when the tracked files differ
    from it ("unknown" outside a git checkout): the code a committed benchmark output measured."""

    def git(*args: str) -> str:
        return subprocess.run(["git", *args], cwd=REPO_ROOT, capture_output=True, text=True, check=True).stdout.strip()

    try:
        head = git("rev-parse", "--short", "HEAD")
        return head + (" + uncommitted changes" if git("status", "--porcelain", "--untracked-files=no") else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
