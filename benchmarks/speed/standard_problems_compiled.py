"""Tag and RockSample on the compiled back end: lowering time and bytes, sims/s beside the Python engine.

    PYTHONPATH=. nice -n 10 python benchmarks/speed/standard_problems_compiled.py

Writes benchmarks/results/standard_problems_compiled.json. Search: depth 30, c = 10, sequential
random rollouts, from the start state and prior, a fresh tree; compiled 20,000 simulations (after a
100-simulation warm-up that loads numba's cache), Python 1,000, in the same process (speeds are
ratios measured side by side; the machine is shared).
"""

from __future__ import annotations

import json
import resource
import time

from hybridsa.domains.rocksample import make_rocksample_problem
from hybridsa.domains.tag import make_tag_problem
from hybridsa.experiments.repo import BENCHMARK_RESULTS
from hybridsa.planners.search.compiled import CompiledMCTS
from hybridsa.planners.search.evaluators import RandomRollout
from hybridsa.planners.search.mcts import MCTS, MCTSSettings

FIELDS = (
    "legal",
    "legal_count",
    "terminal",
    "row_start",
    "row_const",
    "out_s2",
    "out_x2",
    "out_o",
    "out_reward",
    "out_done",
    "out_cum",
    "out_term_start",
    "term_coef",
    "term_fac_start",
    "fac_var",
    "fac_pow",
)


def main():
    rows = []
    for make in (make_tag_problem, lambda: make_rocksample_problem(7, 8), lambda: make_rocksample_problem(11, 11)):
        p = make()
        t = time.perf_counter()
        low = p.model.lower()
        lower_s = time.perf_counter() - t
        st = MCTSSettings(seed=0, max_depth=30, exploration=10.0)
        co = CompiledMCTS(p.model, st, evaluator=RandomRollout(batched=False))
        co.plan(p.initial_state, p.prior, 100)
        co.reset()
        t = time.perf_counter()
        co.plan(p.initial_state, p.prior, 20000)
        co_rate = 20000 / (time.perf_counter() - t)
        py = MCTS(p.model, st, evaluator=RandomRollout(batched=False))
        t = time.perf_counter()
        py.plan(p.initial_state, p.prior, 1000)
        py_rate = 1000 / (time.perf_counter() - t)
        row = {
            "problem": p.name,
            "rows": int(len(low.row_start) - 1),
            "outcomes": len(low.out_s2),
            "lowered_MB": sum(getattr(low, f).nbytes for f in FIELDS) / 1e6,
            "lower_seconds": lower_s,
            "compiled_sims_per_s": co_rate,
            "python_sims_per_s": py_rate,
            "ratio": co_rate / py_rate,
            "peak_rss_MB_so_far": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e3,
        }
        print(json.dumps(row), flush=True)
        rows.append(row)
    out = BENCHMARK_RESULTS / "standard_problems_compiled.json"
    out.write_text(json.dumps({"load_average": list(__import__("os").getloadavg()), "rows": rows}, indent=1))


if __name__ == "__main__":
    main()
