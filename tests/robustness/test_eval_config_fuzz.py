"""Hypothesis fuzzing of eval config values: any value of a budget, exploration, episodes or workers is either
refused naming its key or makes a valid config; never another exception.

Values go in as command-line overrides: parsed by Hydra's override parser and merged into the composed
config as Hydra merges them (``OmegaConf.update(cfg, key, value, merge=True)``, which Hydra wraps in a
ConfigCompositionException naming the override), then :func:`validate_config` and the budget rules of
:func:`planner_rows` run, as ``run`` does before anything is written. Merging into one composed config
instead of composing per example keeps a hundred examples to a second or two.
"""

import copy
import math
from pathlib import Path

from hydra import compose, initialize_config_dir
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.errors import OverrideParseException
from hypothesis import given, settings
from hypothesis import strategies as st
from omegaconf import OmegaConf
from omegaconf.errors import OmegaConfBaseException

from hybridsa.experiments.config import register_configs
from hybridsa.experiments.grid import grid_points, planner_rows
from hybridsa.experiments.run import worker_count
from hybridsa.runs.validate import MAX_BUDGET_SECONDS, MAX_BUDGET_SIMULATIONS, ConfigError, validate_config

CONF = str(Path(__file__).resolve().parents[2] / "conf")
register_configs()
with initialize_config_dir(version_base="1.3", config_dir=CONF):
    BASE = compose("eval", overrides=["eval.progress=false"])
PARSER = OverridesParser.create()
KEYS = [
    "planner.budget",
    "planner.settings.exploration",
    "eval.episodes",
    "eval.workers",
    "baselines.exact.settings.exploration",
]

numbers = st.one_of(
    st.integers(-(10**12), 10**12),
    st.sampled_from([0, 1, MAX_BUDGET_SIMULATIONS, MAX_BUDGET_SIMULATIONS + 1]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e-300, MAX_BUDGET_SECONDS, MAX_BUDGET_SECONDS * (1 + 1e-15), 1e9]),
)


def render(value) -> str:
    """The override text of a value (Hydra's grammar reads repr of ints and floats: 1e+20, inf, nan)."""
    if isinstance(value, list):
        return "[" + ",".join(render(v) for v in value) + "]"
    return repr(value)


values = st.one_of(
    numbers.map(render),
    st.lists(numbers, max_size=4).map(render),
    st.sampled_from(["null", "true", "abc", "''", "1_000", "0x10", "[]", "[1,[2]]", "{a:1}", "1e9", "-inf"]),
    st.text(alphabet="abe019_.-+[],'", max_size=8),
)


def outcome(key: str, text: str) -> str:
    """``refused`` (by name) or ``valid``; any other exception fails the test."""
    try:
        (override,) = PARSER.parse_overrides([f"{key}={text}"])
    except OverrideParseException as err:  # Hydra's grammar; its message may not repeat the override
        assert err.override.startswith(f"{key}="), err
        return "refused"
    cfg = copy.deepcopy(BASE)
    try:
        OmegaConf.update(cfg, key, override.value(), merge=True)
    except OmegaConfBaseException as err:  # Hydra: "Error merging override KEY=VALUE"
        assert err.full_key == key, (err.full_key, err)
        return "refused"
    try:
        validate_config(cfg)
        rows = [row for _, root, _ in grid_points(cfg) for row in planner_rows(root)]
    except ConfigError as err:
        assert str(err).startswith((f"{key}:", f"{key}[")), err
        return "refused"
    check_valid(cfg, rows)
    return "valid"


def check_valid(cfg, rows) -> None:
    """What an accepted config guarantees the run: finite, bounded budgets and settings, >= 1 episode, workers."""
    assert isinstance(cfg.eval.episodes, int) and cfg.eval.episodes >= 1
    assert isinstance(cfg.eval.workers, int) and 1 <= worker_count(cfg.eval.workers, 10, cpus=2) <= 2
    for _, pcfg, budgets in rows:
        assert math.isfinite(pcfg.settings.exploration) and pcfg.settings.exploration >= 0
        for b in budgets:
            assert b is None or (0 < b <= (MAX_BUDGET_SIMULATIONS if isinstance(b, int) else MAX_BUDGET_SECONDS))


@settings(max_examples=200, deadline=None)
@given(st.sampled_from(KEYS), values)
def test_any_value_is_refused_by_name_or_valid(key, text):
    outcome(key, text)


def test_the_defects_are_refused_and_good_values_pass():
    assert outcome("planner.budget", "1e9") == "refused"  # 10^9 seconds per decision
    assert outcome("planner.settings.exploration", "inf") == "refused"
    assert outcome("planner.budget", "null") == "refused"  # the main planner needs one
    assert outcome("eval.workers", "1000") == "valid"  # capped when it runs, not refused
    assert outcome("planner.budget", "[10,0.5]") == "valid"
