"""A planner config's file name is its results label; renamed configs keep working for one release, with a
warning, and old labels in committed episodes read under their new names."""

from __future__ import annotations

import warnings
from pathlib import Path

import pytest
import yaml
from hydra import compose, initialize_config_dir

from hybridsa.experiments.config import register_configs
from hybridsa.experiments.labels import canonical_label
from hybridsa.experiments.repo import CONF_DIR
from hybridsa.experiments.results import COLUMNS, EpisodesFile
from hybridsa.runs.validate import validate_config

PLANNERS = sorted(p.stem for p in (CONF_DIR / "planner").glob("*.yaml"))


def _shims() -> dict[str, str]:
    """Old name -> new name, from the shim files (those that set ``renamed_from``)."""
    out = {}
    for stem in PLANNERS:
        doc = yaml.safe_load((CONF_DIR / "planner" / f"{stem}.yaml").read_text())
        if "renamed_from" in doc:
            assert doc["renamed_from"] == stem, f"{stem}.yaml names another old name: {doc['renamed_from']}"
            (new,) = [d for d in doc["defaults"] if d != "_self_"]
            out[stem] = new
    return out


SHIMS = _shims()


@pytest.fixture(scope="module")
def composed():
    register_configs()
    with initialize_config_dir(version_base="1.3", config_dir=str(CONF_DIR)):
        yield {stem: compose("eval", overrides=[f"planner={stem}"]) for stem in PLANNERS}


def test_every_planner_config_writes_its_file_name(composed):
    wrong = {
        stem: cfg.planner.name
        for stem, cfg in composed.items()
        if cfg.planner.name != SHIMS.get(stem, stem) or (stem in SHIMS) != (cfg.planner.renamed_from is not None)
    }
    assert not wrong, f"planner configs whose results label is not their file name: {wrong}"


def test_a_renamed_config_warns_with_its_new_name(composed):
    assert SHIMS["bamcp_g_seed"] == "bamcp_g_thesis" and SHIMS["bamcp"] == "hp2"
    with pytest.warns(FutureWarning, match="'bamcp_g_seed' is renamed 'bamcp_g_thesis'"):
        validate_config(composed["bamcp_g_seed"])
    with warnings.catch_warnings():  # the new name is quiet
        warnings.simplefilter("error", FutureWarning)
        validate_config(composed["bamcp_g_thesis"])


def test_no_committed_experiment_chooses_an_old_name():
    used = {}
    for path in sorted((CONF_DIR / "experiment").glob("*.yaml")):
        for entry in yaml.safe_load(path.read_text()).get("defaults", []):
            if isinstance(entry, dict):
                for key, choice in entry.items():
                    if "planner" in key and choice in SHIMS:
                        used.setdefault(path.name, []).append(choice)
    assert not used, f"experiments that still choose a renamed planner config: {used}"


def test_old_labels_read_under_their_new_names(tmp_path: Path):
    assert canonical_label("bamcp_g_seed_M200") == "bamcp_g_thesis_M200"
    assert canonical_label("bamcp_pf_seed") == "bamcp_pf_thesis"
    assert canonical_label("bamcp_g_seedling") == "bamcp_g_seedling"  # a prefix ends at "_" or the label's end
    assert canonical_label("hp2") == "hp2"
    f = EpisodesFile(tmp_path / "episodes.csv")
    base = dict.fromkeys(COLUMNS, "0")
    base.update(experiment="x", domain="d", setting="{}", failed="False", engine="compiled")
    for seed, label in ((0, "bamcp_g_seed_M200"), (1, "hp2")):
        f.append({**base, "planner": label, "seed": seed})
    again = EpisodesFile(tmp_path / "episodes.csv")
    assert [r["planner"] for r in again.rows] == ["bamcp_g_thesis_M200", "hp2"]
    assert ("bamcp_g_thesis_M200", "{}", 0) in again.done  # a resumed run under the new name skips the episode
