"""Results labels that were renamed, and the one function that reads an old label as its new name.

A planner config's file name is its results label (``conf/planner/NAME.yaml`` writes ``planner = NAME`` into
episodes.csv; an experiment may name a row itself, as the Ch.5 tables name ``bamcp_g_thesis_M200``).  Where a
rename changed a label, episodes committed or written before it keep the old one.  Every reader of episode rows
(:class:`~hybridsa.experiments.results.EpisodesFile`, the findings' reader) passes the label through
:func:`canonical_label`, so an old file reads, resumes and pairs under the new name, and no committed data has to
be rewritten.

Only renames that are unambiguous go here: the old label meant one planner family in every file that holds it.
"""

from __future__ import annotations

#: Old label prefix -> new one.  "seed" meant the thesis (the seed text) here, and also an RNG seed everywhere
#: else; a prefix covers the per-M labels (``bamcp_g_seed_M200`` -> ``bamcp_g_thesis_M200``).
RENAMED_PREFIXES: dict[str, str] = {
    "bamcp_g_seed": "bamcp_g_thesis",
    "bamcp_pf_seed": "bamcp_pf_thesis",
}


def canonical_label(label: str) -> str:
    """The current name of a results label: ``label`` itself unless it begins with a renamed prefix (followed by
    nothing or ``_``), which is replaced."""
    for old, new in RENAMED_PREFIXES.items():
        if label == old or label.startswith(old + "_"):
            return new + label[len(old) :]
    return label
