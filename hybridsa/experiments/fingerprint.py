"""A run directory's fingerprint: the config and the content of every checkpoint its episodes were played with.

``config_fingerprint.yaml`` lets a killed run resume into its directory and refuses a resume that would mix two
experiments under the same (planner, setting, seed) keys: another config (:func:`config_fingerprint` keeps only the
keys that change finished episodes) or other checkpoint content (:func:`checkpoint_hashes`).
"""

from __future__ import annotations

import hashlib
import logging
import os
from pathlib import Path

import yaml
from omegaconf import DictConfig, ListConfig, OmegaConf

from hybridsa.experiments.grid import grid_points, planner_rows
from hybridsa.experiments.results import atomic_write_text, setting_json
from hybridsa.runs.validate import ConfigError

log = logging.getLogger(__name__)


def config_fingerprint(cfg: DictConfig) -> str:
    """The config with the keys that cannot change finished episodes removed, as sorted YAML.

    Episode counts, workers, progress bars, the interleave order and budget lists only add or skip (planner, setting,
    seed) rows, so a run may resume with other values; anything else (planner settings, domain
    parameters, seeds) would mix results of two experiments under the same keys.
    """
    c = OmegaConf.to_container(cfg, resolve=False)
    c.pop("hydra", None)
    for k in ("episodes", "workers", "progress", "interleave"):
        c.get("eval", {}).pop(k, None)
    for p in [c.get("planner", {}), *c.get("baselines", {}).values()]:
        p.pop("budget", None)
    c.get("experiment", {}).pop("sweep", None)
    c.get("experiment", {}).pop("plot", None)
    return OmegaConf.to_yaml(OmegaConf.create(c), sort_keys=True)


#: The line above the checkpoint section of config_fingerprint.yaml (absent when no row loads a checkpoint,
#: so fingerprints of such configs read as before the section existed).
_CHECKPOINT_MARKER = "# sha256 of every checkpoint a row loads, per row (planner and swept setting)\n"
_CHECKPOINT_KEY = "checkpoint_sha256"


def _checkpoint_values(node, key: str):
    """Yield ``(dotted key, value)`` of every ``checkpoint`` key under a factory config (resolved)."""
    if isinstance(node, DictConfig):
        for name in node:
            if OmegaConf.is_missing(node, name):
                continue
            value = node[name]
            if name == "checkpoint":
                yield f"{key}.{name}", value
            else:
                yield from _checkpoint_values(value, f"{key}.{name}")
    elif isinstance(node, ListConfig):
        for i, value in enumerate(node):
            yield from _checkpoint_values(value, f"{key}[{i}]")


def _sha256(path: str) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def checkpoint_hashes(cfg: DictConfig) -> dict[str, dict[str, dict[str, str]]]:
    """The content of every checkpoint a row loads: ``{row: {config key: {"path", "sha256"}}}``.

    A row is a planner at a swept point (``"<planner> <setting JSON>"``, budgets excluded: they do not
    change the net). The values are the planners' ``factory.checkpoint`` (and any nested ``checkpoint``
    key) after resolution (``${checkpoint}``, ``${repo:...}``), read as the loaders read them: relative
    to the working directory. A null checkpoint is left to the planner, which refuses it by name.

    Why content, not path: a net file replaced under the same name would otherwise resume into a
    directory of episodes played by the old net, and the summary would mix two nets.

    Raises:
        ConfigError: a checkpoint file does not exist or cannot be read (naming the key and the file).
    """
    out: dict[str, dict[str, dict[str, str]]] = {}
    digests: dict[str, str] = {}  # one read per file, however many rows load it
    for _, root, named in grid_points(cfg):
        for key, pcfg, _budgets_ in planner_rows(root):
            for ckey, value in _checkpoint_values(pcfg.factory, f"{key}.factory"):
                if value is None:
                    continue
                path = os.path.abspath(os.path.expanduser(str(value)))
                if path not in digests:
                    try:
                        digests[path] = _sha256(path)
                    except OSError as err:
                        where = f" (at sweep point {named})" if named else ""
                        raise ConfigError(
                            f"{ckey}: checkpoint {value!r}{where} cannot be read: "
                            f"{err.strerror or err} (train one with python train/train.py "
                            "domain=<domain>, or pass checkpoint=PATH)"
                        ) from None
                out.setdefault(f"{pcfg.name} {setting_json(named)}", {})[ckey] = {"path": path, "sha256": digests[path]}
    return out


def fingerprint_text(config_yaml: str, checkpoints: dict) -> str:
    """config_fingerprint.yaml: the config part (:func:`config_fingerprint`), then the checkpoint section."""
    if not checkpoints:
        return config_yaml
    return config_yaml + _CHECKPOINT_MARKER + yaml.safe_dump({_CHECKPOINT_KEY: checkpoints}, sort_keys=True)


def _split_fingerprint(text: str) -> tuple[str, dict | None]:
    """``(config part, checkpoint section)``; the section is None in a file without one."""
    config_yaml, marker, rest = text.partition(_CHECKPOINT_MARKER)
    if not marker:
        return text, None
    return config_yaml, (yaml.safe_load(rest) or {}).get(_CHECKPOINT_KEY, {})


def _episode_rows_on_disk(path: Path) -> int:
    """Complete data rows of an episodes.csv (0 if missing): a torn last line does not count."""
    if not path.exists():
        return 0
    return max(0, path.read_text().count("\n") - 1)


def _changed_checkpoints(theirs: dict, mine: dict) -> list[str]:
    """A line per checkpoint whose content differs between the finished rows and this run's same rows."""
    lines = []
    for row in sorted(set(theirs) & set(mine)):
        for ckey in sorted(set(theirs[row]) & set(mine[row])):
            old, new = theirs[row][ckey], mine[row][ckey]
            if old["sha256"] != new["sha256"]:
                moved = "" if old["path"] == new["path"] else f" (was {old['path']})"
                lines.append(
                    f"  {ckey} = {new['path']}{moved} for row {row}: sha256 {old['sha256'][:12]}... "
                    f"when its episodes ran, {new['sha256'][:12]}... now"
                )
    return lines


def check_fingerprint(cfg: DictConfig, out: Path, checkpoints: dict | None = None) -> None:
    """Refuse to resume into a run directory written by a different config or with other checkpoint content.

    * no fingerprint yet: it is written (unless episodes from before fingerprints existed are there:
      those are accepted as they are);
    * the directory holds no episode (an earlier run failed before its first): the fingerprint is
      replaced, so the corrected command runs;
    * the config differs: refused, with a diff;
    * a checkpoint a finished row loaded has other content now: refused, naming the file;
    * otherwise the fingerprint is updated with the checkpoints of rows it did not list (new swept
      points, or a fingerprint from before checkpoint hashes, which cannot be checked: a warning).

    Args:
        checkpoints: :func:`checkpoint_hashes` of ``cfg`` (computed if None).

    Raises:
        ValueError: a different config or checkpoint content; the message says which.
    """
    path = out / "config_fingerprint.yaml"
    checkpoints = checkpoint_hashes(cfg) if checkpoints is None else checkpoints
    mine_cfg = config_fingerprint(cfg)
    mine = fingerprint_text(mine_cfg, checkpoints)
    rows = _episode_rows_on_disk(out / "episodes.csv")
    if not path.exists():
        if rows == 0:
            atomic_write_text(path, mine)
        # else: results from before fingerprints existed: accepted as they are
        return
    theirs = path.read_text()
    if theirs == mine:
        return
    if rows == 0:
        log.warning("%s holds no episodes yet: the fingerprint of the earlier run is replaced by this config's", out)
        atomic_write_text(path, mine)
        return
    theirs_cfg, theirs_ck = _split_fingerprint(theirs)
    if theirs_cfg != mine_cfg:
        import difflib

        diff = "".join(
            list(
                difflib.unified_diff(
                    theirs_cfg.splitlines(True), mine_cfg.splitlines(True), "finished episodes", "this run"
                )
            )[:40]
        )
        raise ValueError(
            f"{out} holds episodes of a different config; resuming would mix them. "
            f"Use another hydra.run.dir, or delete the directory.\n{diff}"
        )
    changed = _changed_checkpoints(theirs_ck or {}, checkpoints)
    if changed:
        raise ValueError(
            f"{out} holds episodes played by other checkpoint content; resuming would mix two nets. "
            "Restore the file, or use another hydra.run.dir.\n" + "\n".join(changed)
        )
    if theirs_ck is None and checkpoints:
        log.warning(
            "%s was written before checkpoint contents were fingerprinted: the nets of its finished "
            "episodes cannot be checked; this run's are recorded from now on",
            out,
        )
    merged = {row: dict((theirs_ck or {}).get(row, {}), **ck) for row, ck in checkpoints.items()}
    merged.update({row: ck for row, ck in (theirs_ck or {}).items() if row not in merged})
    atomic_write_text(path, fingerprint_text(mine_cfg, merged))
