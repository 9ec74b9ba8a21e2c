"""The experiment smoke test's log: every row it ran, printed at the end of the session (CI shows the list)."""

from __future__ import annotations

import pytest

_SMOKE_ROWS = pytest.StashKey[list]()


@pytest.fixture(scope="session")
def smoke_log(request) -> list:
    """The list the smoke test appends its ``SmokeRow``s to."""
    return request.config.stash.setdefault(_SMOKE_ROWS, [])


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    rows = config.stash.get(_SMOKE_ROWS, [])
    if not rows:
        return
    names = sorted({r.experiment for r in rows})
    terminalreporter.section(f"experiment smoke: {len(rows)} rows of {len(names)} experiments")
    for name in names:
        mine = [r for r in rows if r.experiment == name]
        terminalreporter.write_line(f"{name}: " + ", ".join(f"{r.planner}[{r.engine}]" for r in mine))
