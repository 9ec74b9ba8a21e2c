"""Load modules of eval/ (scripts and the report helpers beside them, which are not a package)."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

EVAL_DIR = Path(__file__).resolve().parents[1] / "eval"


def load_eval_module(name: str):
    """Import ``eval/<name>.py`` (eval/ goes on sys.path, as when its scripts run)."""
    if str(EVAL_DIR) not in sys.path:
        sys.path.insert(0, str(EVAL_DIR))
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, EVAL_DIR / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


BENCH_DIR = Path(__file__).resolve().parents[1] / "benchmarks"


def benchmark_path(name: str) -> Path:
    """The one ``benchmarks/**/<name>.py`` (its folder: speed/, peers/, chapters/, probes/ or tools/)."""
    found = sorted(p for p in BENCH_DIR.rglob(f"{name}.py") if "results" not in p.relative_to(BENCH_DIR).parts)
    if len(found) != 1:
        raise FileNotFoundError(f"{len(found)} scripts named {name}.py under {BENCH_DIR}: {found}")
    return found[0]


def load_benchmark(name: str):
    """Import the script ``benchmarks/**/<name>.py`` by its name (the benchmarks are scripts, not a package)."""
    spec = importlib.util.spec_from_file_location(name, benchmark_path(name))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
