"""The recorded episode rows of benchmarks/tools/behaviour_snapshot.py still come out the same.

The rows were recorded before the architecture refactor (engine in parts, one planner factory);
a change that alters any seeded episode of these cases (returns, steps, simulations) fails here.
The full set of cases runs with ``python benchmarks/tools/behaviour_snapshot.py``.
"""

import pytest

from tests.eval_modules import load_benchmark

snapshot = load_benchmark("behaviour_snapshot")


@pytest.mark.parametrize("case", ["tiger", "grid5"])
def test_recorded_rows_unchanged(case):
    assert snapshot.first_difference(snapshot.read_case(case), snapshot.run_case(case)) is None


def test_a_changed_row_is_reported():
    rows = snapshot.read_case("grid5")
    changed = [dict(r) for r in rows]
    changed[1]["return"] = "-1.0"
    assert "return '-1.0' != recorded" in snapshot.first_difference(rows, changed)


def test_a_missing_row_is_reported():
    rows = snapshot.read_case("tiger")
    assert "missing" in snapshot.first_difference(rows, rows[1:])
