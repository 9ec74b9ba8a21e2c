"""First-call cost of the compiled search: a cold compile and a load from numba's on-disk cache.

Every model family lowers to arrays of the same types, so the kernel has one specialisation and
these costs are paid once per process, whatever the domain.  Each figure is one fresh Python
process whose ``NUMBA_CACHE_DIR`` is a private empty folder (cold: compile and write the cache)
or that folder again (warm: load it), timing the first ``plan()`` on Tiger after the imports.

    python benchmarks/speed/compile_time.py        # prints compile_s=... cache_load_s=...
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile

from hybridsa.experiments.repo import REPO_ROOT

ROOT = REPO_ROOT

PROBE = """
import json, time
from hybridsa.domains.tiger import make_tiger, tiger_prior
from hybridsa.planners.search.compiled import CompiledMCTS
m = make_tiger(); b = tiger_prior(m)
t = time.perf_counter(); CompiledMCTS(m, max_depth=10).plan(0, b, 10); first = time.perf_counter() - t
t = time.perf_counter(); CompiledMCTS(m, max_depth=10).plan(0, b, 10); second = time.perf_counter() - t
print(json.dumps({"first_call_s": first, "second_call_s": second}))
"""


def first_calls() -> dict:
    """``{"compile_s", "cache_load_s", "warm_call_s"}`` measured in two fresh processes."""
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache, PYTHONPATH=str(ROOT))
        runs = [
            json.loads(
                subprocess.run(
                    [sys.executable, "-c", PROBE], env=env, cwd=ROOT, check=True, capture_output=True, text=True
                )
                .stdout.strip()
                .splitlines()[-1]
            )
            for _ in range(2)
        ]
    return {
        "compile_s": runs[0]["first_call_s"],
        "cache_load_s": runs[1]["first_call_s"],
        "warm_call_s": runs[1]["second_call_s"],
    }


if __name__ == "__main__":
    r = first_calls()
    print(f"compile_s={r['compile_s']:.2f} cache_load_s={r['cache_load_s']:.2f} warm_call_s={r['warm_call_s']:.4f}")
