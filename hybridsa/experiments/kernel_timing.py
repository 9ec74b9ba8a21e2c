"""Timing the compiled search loop against its own past, alternated in one process (for benchmarks/speed/).

Why in one process: two processes on the shared 2-core machine differed by ±30 % (benchmarks/speed/kernel_ab.py).
:func:`baseline_loop` loads ``simulate`` of ``kernel.py`` as it was at a git commit, beside today's package (its
helpers are today's); :func:`alternate` times calls rep by rep, the order reversed every other rep.
"""

from __future__ import annotations

import importlib.util
import subprocess
import time
from pathlib import Path

from hybridsa.experiments.repo import REPO_ROOT

KERNEL = "hybridsa/planners/search/compiled/kernel.py"


def baseline_loop(commit: str, folder: Path, name: str = "baseline_kernel_loop"):
    """``simulate`` of the compiled kernel as it was at ``commit``, imported from a copy written into ``folder``."""
    src = subprocess.run(
        ["git", "-C", str(REPO_ROOT), "show", f"{commit}:{KERNEL}"], capture_output=True, text=True, check=True
    ).stdout
    path = folder / f"{name}.py"
    path.write_text(src)
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.simulate


def alternate(calls: dict, sims: int, reps: int) -> dict[str, list[float]]:
    """``{name: [sims/s per rep]}`` of ``calls`` (each runs ``sims`` simulations), alternated rep by rep, the order
    reversed every other rep; one untimed call of each first (compile, or load from numba's cache)."""
    rates = {name: [] for name in calls}
    for f in calls.values():
        f()
    for rep in range(reps):
        for name, f in list(calls.items())[:: 1 if rep % 2 else -1]:
            t0 = time.perf_counter()
            f()
            rates[name].append(sims / (time.perf_counter() - t0))
    return rates
