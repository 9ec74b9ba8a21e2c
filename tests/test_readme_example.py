"""The worked example of a new domain (docs/adding_a_domain.md, linked from the README) must run as written."""

import re
from pathlib import Path

PAGE = Path(__file__).resolve().parents[1] / "docs" / "adding_a_domain.md"


def test_adding_a_domain_example_runs(capsys):
    code = re.search(r"```python\n(.*?)```", PAGE.read_text(), re.DOTALL).group(1)
    namespace: dict = {}
    exec(compile(code, "docs/adding_a_domain.md", "exec"), namespace)  # noqa: S102 (the page's own example)
    out = capsys.readouterr().out
    assert "POMCP asks the" in out
    # Hand check: with 4 tries and p_expert = 1/2, asking the human first is worth it
    # (P(success) 0.6 vs 0.5), and the exact value is finite and above -4 (the worst case).
    exact = namespace["exact"]
    assert -4.0 < exact.value < -1.0
    assert namespace["plan"].action == 1
    problem = namespace["make_helper_problem"]()
    assert problem.max_steps == 4 and problem.finite_horizon
