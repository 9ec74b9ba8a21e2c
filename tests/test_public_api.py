import subprocess
import sys

import hybridsa


def test_public_names_resolve():
    for name in hybridsa.__all__:
        assert getattr(hybridsa, name) is not None, name


def test_top_level_import_does_not_pull_torch():
    code = "import sys, hybridsa; print('torch' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


def test_the_readme_five_line_example_plans_compiled_on_a_pomdp_file():
    """The README's first Python block: read_pomdp, make_planner (backend auto) and plan, on the compiled engine."""
    import re
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    code = re.search(r"```python\n(.*?)```", (root / "README.md").read_text(), re.DOTALL).group(1)
    assert len([line for line in code.splitlines() if line.strip()]) == 5
    out = subprocess.run([sys.executable, "-c", code], cwd=root, capture_output=True, text=True, check=True).stdout
    assert out.split() == ["listen", "compiled"]


def test_make_planner_takes_a_problem_a_file_or_a_model_and_refuses_unknown_settings():
    import pytest

    from hybridsa.domains.tiger import make_tiger_problem

    problem = make_tiger_problem()
    for target in (problem, problem.model):
        res = hybridsa.make_planner(target, max_depth=5, seed=1).plan(problem.initial_state, problem.prior, 200)
        assert res.info["engine"] == "compiled" and res.simulations == 200
    py = hybridsa.make_planner(problem, backend="python", max_depth=5).plan(problem.initial_state, problem.prior, 50)
    assert py.info["engine"] == "python"
    with pytest.raises(ValueError, match="unknown settings \\['depth'\\]"):
        hybridsa.make_planner(problem, depth=5)
    assert hybridsa.CompiledMCTS.__name__ == "CompiledMCTS"
