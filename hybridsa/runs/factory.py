"""Deprecated name of :mod:`hybridsa.runs.build_planner` (the planner from a config); works until the next release."""

import warnings

from hybridsa.runs.build_planner import (  # noqa: F401
    build_planner,
    factory_target,
    has_guard,
    planner_belief,
    settings_of,
    unfit_reason,
    uses_budget,
)

warnings.warn(
    "hybridsa.runs.factory moved to hybridsa.runs.build_planner; the old name works until the next release",
    DeprecationWarning,
    stacklevel=2,
)
