"""The planner factory picks and refuses back ends with clear errors; engines refuse a missing budget."""

from dataclasses import replace

import pytest

from hybridsa.domains.tiger import make_tiger_problem
from hybridsa.models.memo import cached, per_model
from hybridsa.planners.make import mcts
from hybridsa.planners.search.mcts import MCTSSettings


class Unlowered:
    """A model without ``lower()`` (every attribute but that one is the wrapped model's)."""

    def __init__(self, model):
        self._model = model

    def __getattr__(self, name):
        if name == "lower":
            raise AttributeError(name)
        return getattr(self._model, name)


def unlowered_tiger():
    tiger = make_tiger_problem(max_steps=4)
    return replace(tiger, model=Unlowered(tiger.model))


def test_auto_picks_compiled_where_it_lowers_and_python_elsewhere():
    tiger = make_tiger_problem(max_steps=4)
    assert mcts(tiger, 0, MCTSSettings(max_depth=4)).plan(0, tiger.prior, 50).info["engine"] == "compiled"
    assert (
        mcts(tiger, 0, MCTSSettings(max_depth=4), backend="python").plan(0, tiger.prior, 50).info["engine"] == "python"
    )
    other = unlowered_tiger()
    res = mcts(other, 0, MCTSSettings(max_depth=5)).plan(other.initial_state, other.prior, 20)
    assert res.info["engine"] == "python"


def test_backend_errors_name_the_problem():
    other = unlowered_tiger()
    with pytest.raises(ValueError, match="backend 'compiled': Unlowered .* does not lower"):
        mcts(other, 0, MCTSSettings(), backend="compiled")
    with pytest.raises(ValueError, match="backend must be one of"):
        mcts(other, 0, MCTSSettings(), backend="gpu")


@pytest.mark.parametrize("backend", ["python", "compiled"])
def test_plan_without_a_budget_is_refused(backend):
    tiger = make_tiger_problem(max_steps=4)
    with pytest.raises(ValueError, match="plan needs a budget"):
        mcts(tiger, 0, MCTSSettings(max_depth=4), backend=backend).plan(0, tiger.prior, None)


def test_per_model_memo_computes_once_and_skips_unreferenceable_keys():
    class M:
        pass

    m, calls = M(), []
    assert per_model(m, "k", lambda: calls.append(1) or 7) == 7
    assert per_model(m, "k", lambda: calls.append(1) or 8) == 7 and calls == [1]
    assert cached(m, "k") == 7 and cached(m, "other") is None and cached(3, "k") is None
    assert per_model(3, "k", lambda: 9) == 9  # an int cannot be weakly referenced: computed, not cached
