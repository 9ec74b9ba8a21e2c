"""benchmarks/chapters/sweep_table.py: one row per variant folder, the t-interval of each arm."""

import gzip
import json

from tests.eval_modules import load_benchmark

sweep_table = load_benchmark("sweep_table")


def _write(folder, rows):
    folder.mkdir(parents=True)
    lines = ["planner,setting,seed,return"]
    lines += [f'{p},"{json.dumps(s).replace(chr(34), chr(34) * 2)}",{seed},{r}' for p, s, seed, r in rows]
    (folder / "episodes.csv.gz").write_bytes(gzip.compress(("\n".join(lines) + "\n").encode()))


def test_each_variant_row_has_its_arms_intervals(tmp_path):
    _write(tmp_path / "c1", [("g", {"budget": 100}, s, 1.0 + s) for s in range(3)])
    _write(tmp_path / "c2", [("g", {"budget": 100}, s, 5.0) for s in range(2)] + [("g", {"budget": 1000}, 0, 7.0)])
    out = sweep_table.table(tmp_path).splitlines()
    assert out[0] == "| variant | g budget=100 | g budget=1000 |"
    # returns 1, 2, 3: mean 2, sd 1, t(2) 4.303 -> half-width 2.48
    assert out[2] == "| c1 | 2.00 [-0.48, 4.48] (3) |  |"
    assert out[3].startswith("| c2 | 5.00 [5.00, 5.00] (2) | 7.00 [")
