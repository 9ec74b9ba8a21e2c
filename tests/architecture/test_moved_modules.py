"""The planners' old module names still import, as the same modules, with a DeprecationWarning naming the new one."""

import importlib
import subprocess
import sys

import pytest

from hybridsa.planners import MOVED, new_name


def test_every_moved_name_points_at_a_module_that_exists():
    for old, new in MOVED.items():
        assert importlib.util.find_spec(f"hybridsa.planners.{new}") is not None, (old, new)
    assert new_name("hybridsa.planners.compiled.kernel") == "hybridsa.planners.search.compiled.kernel"
    assert new_name("hybridsa.planners.search.mcts") is None and new_name("hybridsa.types") is None


def test_an_old_name_imports_the_new_module_with_a_warning():
    # a fresh interpreter: in this one the old names may be imported already (no second warning)
    code = (
        "import warnings; warnings.simplefilter('error', DeprecationWarning)\n"
        "import hybridsa.planners.search.mcts as new\n"
        "try:\n    import hybridsa.planners.mcts\nexcept DeprecationWarning as w:\n    print('warned:', w)\n"
        "warnings.simplefilter('ignore')\nimport hybridsa.planners.mcts as old\nprint(old is new)\n"
        "from hydra.utils import get_method\nprint(get_method('hybridsa.planners.factory.mcts').__module__)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert "warned: hybridsa.planners.mcts moved to hybridsa.planners.search.mcts" in out
    assert "True" in out and "hybridsa.planners.make" in out


def test_an_unknown_name_still_fails():
    with pytest.raises(ModuleNotFoundError):
        importlib.import_module("hybridsa.planners.no_such_module")
