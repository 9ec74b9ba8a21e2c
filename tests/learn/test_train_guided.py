"""Checkpoints (atomic, checksummed, fallback), resume determinism, the train smoke run through
hydra.compose, TensorBoard scalars, and guided search behind the Planner contract."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch
from hydra import compose, initialize_config_dir
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

from hybridsa.domains.tiger import make_tiger_problem
from hybridsa.learn.checkpoint import CheckpointError, latest_valid, load_checkpoint, save_checkpoint
from hybridsa.learn.config import register_train_configs
from hybridsa.learn.guide import load_guide
from hybridsa.learn.guided import NetGreedyPolicy, guided_mcts
from hybridsa.learn.trainer import train
from hybridsa.planners.search.mcts import MCTSSettings
from tests.contracts import check_planner

CONF = str(Path(__file__).resolve().parents[2] / "conf")
register_train_configs()
TINY = [
    "domain=tiger_h8",
    "trainer.updates_per_iteration=100",
    "trainer.selfplay_episodes=2",
    "trainer.selfplay_budget=20",
    "trainer.eval_episodes=2",
    "trainer.eval_budget=10",
    "trainer.progress=false",
    "trainer.batch_size=32",
    "trainer.buffer_capacity=2000",
]


def compose_train(overrides=()):
    with initialize_config_dir(version_base="1.3", config_dir=CONF):
        return compose("train", overrides=TINY + list(overrides))


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    """A 3-iteration tiny run on 8-step Tiger (shared by the tests below)."""
    out = tmp_path_factory.mktemp("run")
    metrics = train(compose_train(["trainer.iterations=3"]), out)
    return out, metrics


def test_checkpoint_checksum_refuses_truncated_and_corrupt(tmp_path):
    p = save_checkpoint(tmp_path / "c.pt", {"x": torch.arange(5), "meta": {"a": 1}})
    assert load_checkpoint(p)["meta"] == {"a": 1}
    raw = p.read_bytes()
    (tmp_path / "t.pt").write_bytes(raw[:-7])
    with pytest.raises(CheckpointError, match="t.pt.*corrupt or truncated"):
        load_checkpoint(tmp_path / "t.pt")
    bad = bytearray(raw)
    bad[-3] ^= 0xFF
    (tmp_path / "b.pt").write_bytes(bytes(bad))
    with pytest.raises(CheckpointError, match="sha256"):
        load_checkpoint(tmp_path / "b.pt")
    (tmp_path / "h.pt").write_bytes(raw[:10])
    with pytest.raises(CheckpointError, match="header"):
        load_checkpoint(tmp_path / "h.pt")
    with pytest.raises(CheckpointError, match="does not exist"):
        load_checkpoint(tmp_path / "missing.pt")
    assert not list(tmp_path.glob(".*tmp*"))  # the temporary file was renamed away


def test_train_smoke_writes_checkpoint_tensorboard_and_learns(trained):
    out, m = trained
    assert m["iteration"] == 3
    ck = load_checkpoint(out / "checkpoint.pt")
    assert ck["iteration"] == 3 and ck["meta"]["domain"] == "tiger-reset"
    assert sorted(p.name for p in (out / "checkpoints").iterdir()) == ["iter_0002.pt", "iter_0003.pt"]
    acc = EventAccumulator(str(out / "tb"), size_guidance={"scalars": 0, "histograms": 0})
    acc.Reload()
    tags = set(acc.Tags()["scalars"])
    for tag in (
        "loss/value",
        "loss/policy",
        "value_error/heldout_rmse",
        "eval/return_mean",
        "search/simulations_per_s",
        "buffer/size",
    ):
        assert tag in tags, tag
        assert [e.step for e in acc.Scalars(tag)] == [0, 1, 2]
    assert acc.Tags()["histograms"]
    sizes = [e.value for e in acc.Scalars("buffer/size")]
    assert sizes[0] < sizes[1] < sizes[2]  # self-play adds rows every iteration
    # V* of 8-step Tiger spans about -10..17: a trained net is far closer than that on held-out beliefs.
    rmse = [e.value for e in acc.Scalars("value_error/heldout_rmse")]
    assert rmse[-1] < 3.0 and rmse[-1] < rmse[0]
    # The trainer's own log: one line per iteration; the regret is paired with the exact policy's returns.
    import json

    lines = [json.loads(ln) for ln in (out / "metrics.jsonl").read_text().splitlines()]
    assert [r["iteration"] for r in lines] == [0, 1, 2]
    for r, e in zip(lines, acc.Scalars("eval/regret_paired")):
        assert r["eval/regret_paired"] == pytest.approx(e.value, rel=1e-6)
        assert r["eval/regret_paired"] == pytest.approx(r["eval/exact_return_mean"] - r["eval/return_mean"])
        assert r["eval/regret_vs_vstar"] == pytest.approx(r["eval/exact_value"] - r["eval/return_mean"])
        assert r["eval/regret_paired_ci95"] >= 0 and r["value_error/table_rmse"] > 0


def test_exact_weight_mixes_exact_and_search_targets(tmp_path):
    """w * exact + (1 - w) * search on a belief the exact tree holds; rows it does not hold keep the search's."""
    from hybridsa.learn.data import search_targets
    from hybridsa.learn.trainer import Trainer

    tr = Trainer(compose_train(["trainer.exact_weight=0.25"]), tmp_path)
    p, enc = tr.problem, tr.encoder
    rows = [
        {
            "features": enc(0, p.prior, 8),
            "root_value": 4.0,
            "return_to_go": 0.0,
            "visits": np.array([6, 2, 0]),
            "mask": np.ones(3, bool),
            "key": key,
        }
        for key in [(8, 0, p.prior.key()), None]
    ]
    td = search_targets(rows)
    tr._relabel(td, rows, 0.25)
    v_star = tr.solver.value
    assert float(td["value"][0]) == pytest.approx(0.25 * v_star + 0.75 * 4.0, rel=1e-5)
    assert td["policy"][0].tolist() == pytest.approx([0.25 + 0.75 * 0.75, 0.75 * 0.25, 0.0])  # listen is optimal
    assert float(td["value"][1]) == 4.0 and td["policy"][1].tolist() == pytest.approx([0.75, 0.25, 0.0])
    from hybridsa.runs.validate import ConfigError, validate_config

    with pytest.raises(ConfigError, match="exact_weight"):
        validate_config(compose_train(["trainer.exact_weight=1.5"]))


def test_resume_after_stop_equals_uninterrupted(trained, tmp_path):
    out, _ = trained
    train(compose_train(["trainer.iterations=2"]), tmp_path)
    # A kill while writing the next checkpoint leaves a damaged newest file: resume skips it.
    (tmp_path / "checkpoints" / "iter_0003.pt").write_bytes(b"HYBRIDSA-CKPT-1\n" + b"0" * 70)
    with pytest.warns(UserWarning, match="iter_0003.pt.*falling back"):
        assert latest_valid(tmp_path / "checkpoints")[1]["iteration"] == 2
    with pytest.warns(UserWarning, match="falling back"):
        train(compose_train(["trainer.iterations=3", "trainer.resume=true"]), tmp_path)
    a, b = load_checkpoint(out / "checkpoint.pt"), load_checkpoint(tmp_path / "checkpoint.pt")
    assert a["iteration"] == b["iteration"] == 3
    for k in a["net"]:
        assert torch.equal(a["net"][k], b["net"][k]), k
    from hybridsa.learn.data import make_buffer

    ra, rb = make_buffer(2000, 32), make_buffer(2000, 32)
    ra.load_state_dict(a["buffer"])
    rb.load_state_dict(b["buffer"])
    assert len(ra) == len(rb) > 0
    for key in ("features", "value", "policy", "mask"):  # the filled rows (checkpoints zero the tail)
        assert torch.equal(ra[: len(ra)][key], rb[: len(rb)][key]), key
    assert a["rng"]["numpy"] == b["rng"]["numpy"] and torch.equal(a["rng"]["torch"], b["rng"]["torch"])
    acc = EventAccumulator(str(tmp_path / "tb"), size_guidance={"scalars": 0})
    acc.Reload()
    assert [e.step for e in acc.Scalars("loss/total")] == [0, 1, 2]
    import json

    assert [json.loads(ln)["iteration"] for ln in (tmp_path / "metrics.jsonl").read_text().splitlines()] == [0, 1, 2]


def test_bad_trainer_override_is_named():
    from hydra.errors import ConfigCompositionException

    with pytest.raises(ConfigCompositionException, match="iterations"):
        compose_train(["trainer.iterations=abc"])


def test_guided_search_passes_planner_contract(trained):
    out, _ = trained
    p = make_tiger_problem(max_steps=8)
    planner = guided_mcts(
        p,
        seed=0,
        settings=MCTSSettings(max_depth=8, exploration=20.0, selection="puct"),
        checkpoint=str(out / "checkpoint.pt"),
    )
    res = check_planner(planner, 0, p.prior, p.model, simulations=100)
    assert res.info["net_forwards"] <= res.info["net_calls"]
    # At the uniform prior with 8 steps to go, listening is optimal (opening risks -100).
    planner.reset()
    assert planner.plan(0, p.prior, 100, steps_left=8).action == 0
    from hybridsa.planners.solvers.exact import ExactSolver

    exact = ExactSolver(p.model, 0, p.prior, 8)
    pol = NetGreedyPolicy(p.model, str(out / "checkpoint.pt"))
    pol.reset()
    b, acts = p.prior, []
    for t in range(3):  # growls on the left: listen, listen, then open the right door
        acts.append(pol.act(0, b))
        assert acts[-1] == int(np.argmax(exact.q_values(0, b, 8 - t)))
        b = b.update(0, 0, 0, 0)
    assert acts == [0, 0, 2]


def test_missing_and_incompatible_checkpoints_name_both(trained, tmp_path):
    out, _ = trained
    p = make_tiger_problem(max_steps=8)
    planner = guided_mcts(p, 0, MCTSSettings(selection="puct"), str(tmp_path / "nope.pt"))  # lazy
    planner.reset()  # lazy: loads at the first plan
    with pytest.raises(CheckpointError, match="nope.pt.*does not exist"):
        planner.plan(0, p.prior, 10)
    from dataclasses import replace

    other = replace(p, name="uav")
    with pytest.raises(
        CheckpointError,
        match="trained on domain 'tiger-reset' \\(feature size 13.*this problem is domain 'uav' \\(feature size 13",
    ):
        load_guide(out / "checkpoint.pt", other)
    from hybridsa.domains.tiger import make_tiger

    episodic = make_tiger("episodic")
    with pytest.raises(CheckpointError, match="feature size 13.*feature size 14"):
        load_guide(out / "checkpoint.pt", replace(p, model=episodic))
    with pytest.raises(
        CheckpointError, match="horizon of 8 decisions on domain 'tiger-reset', but this problem has 40"
    ):
        load_guide(out / "checkpoint.pt", replace(p, max_steps=40))


def test_guides_are_memoised_per_file_and_problem_and_checked_on_each_new_pair(trained, tmp_path):
    """The eval loop builds a planner per episode: the checked net is built once per (file, problem), a rewritten
    file is read again, and a problem it does not fit is still refused after a hit."""
    import shutil

    out, _ = trained
    p = make_tiger_problem(max_steps=8)
    ck = tmp_path / "c.pt"
    shutil.copy(out / "checkpoint.pt", ck)
    a, b = load_guide(ck, p), load_guide(ck, p)
    assert a is not b and a.net is b.net  # fresh memo/counters per planner, one net
    from dataclasses import replace

    with pytest.raises(CheckpointError, match="horizon of 8 decisions"):
        load_guide(ck, replace(p, max_steps=40))
    save_checkpoint(ck, load_checkpoint(ck))  # rewritten (new mtime): read again
    import os

    os.utime(ck, ns=(1, 1))
    assert load_guide(ck, p).net is not a.net


def test_a_net_trained_on_other_problem_parameters_is_refused_by_name(trained, tmp_path):
    """Same domain name, another parameter (Ch.6's sigma): the checkpoint's problem_info names the difference."""
    from dataclasses import replace

    out, _ = trained
    payload = load_checkpoint(out / "checkpoint.pt")
    assert "problem_info" in payload["meta"]  # the trainer records the problem's scalar parameters
    assert set(payload["meta"]["trained_with"]) == {"targets", "belief_at", "value_target", "search"}
    payload["meta"]["problem_info"] = {"sigma": 0.1, "note": "x"}
    save_checkpoint(tmp_path / "c.pt", payload)
    p = make_tiger_problem(max_steps=8)
    load_guide(tmp_path / "c.pt", replace(p, info={**p.info, "sigma": 0.1}))  # the same: accepted
    with pytest.raises(CheckpointError, match="with sigma = 0.1, but this problem has sigma = 0.3"):
        load_guide(tmp_path / "c.pt", replace(p, info={**p.info, "sigma": 0.3}))


def test_eval_configs_build_guided_planners(trained):
    from hybridsa.experiments.config import register_configs
    from hybridsa.runs.build_planner import build_planner

    register_configs()
    out, _ = trained
    with initialize_config_dir(version_base="1.3", config_dir=CONF):
        cfg = compose(
            "eval", overrides=["experiment=guided_vs_pure", "domain=tiger_h8", f"checkpoint={out}/checkpoint.pt"]
        )
    from hydra.utils import instantiate

    problem = instantiate(cfg.domain.factory)
    nets = [cfg.planner, cfg.baselines.net_greedy]
    assert [p.factory.checkpoint for p in nets] == [f"{out}/checkpoint.pt"] * 2  # one override sets every net
    for pcfg in nets:
        pl = build_planner(pcfg, problem, seed=1)
        pl.reset()
        assert pl.plan(0, problem.prior, 20, steps_left=8).action in (0, 1, 2)
    # Every row that uses the net refuses it for another horizon, by name (the 8-step net in a 40-step run).
    from dataclasses import replace

    longer = replace(problem, max_steps=40)
    for pcfg in nets:
        pl = build_planner(pcfg, longer, seed=1)
        pl.reset()
        with pytest.raises(
            CheckpointError, match="horizon of 8 decisions on domain 'tiger-reset', but this problem has 40"
        ):
            pl.plan(0, longer.prior, 20, steps_left=40)
        pl = build_planner(pcfg, replace(problem, name="uav"), seed=1)
        pl.reset()
        with pytest.raises(CheckpointError, match="trained on domain 'tiger-reset'.*this problem is domain 'uav'"):
            pl.plan(0, problem.prior, 20, steps_left=8)


def _tiger_selfplay_job(trained) -> tuple[dict, list]:
    """A pure-search self-play job on 4-step Tiger with the trained run's features, and three episode seeds."""
    out, _ = trained
    ck = load_checkpoint(out / "checkpoint.pt")
    job = {
        "domain_factory": {"_target_": "hybridsa.domains.tiger.make_tiger_problem", "max_steps": 4},
        "settings": {"max_depth": 4, "exploration": 20.0, "selection": "puct"},
        "budget": 15,
        "payload": None,
        "feature_spec": ck["meta"]["features"],
    }
    return job, [(11, 12), (13, 14), (15, 16)]


@pytest.mark.slow  # two spawn workers each import torch: ~40 s on the shared 2-core machine
def test_selfplay_rows_do_not_depend_on_worker_count(trained):
    from hybridsa.learn.selfplay import run_jobs, split_seeds

    job, seeds = _tiger_selfplay_job(trained)
    one = run_jobs([{**job, "seeds": seeds}], 0)[0]
    two = run_jobs([{**job, "seeds": part} for part in split_seeds(seeds, 2)], 2)
    assert one["returns"] == two[0]["returns"] + two[1]["returns"]
    rows = two[0]["rows"] + two[1]["rows"]
    assert len(rows) == len(one["rows"])
    for r1, r2 in zip(one["rows"], rows):
        np.testing.assert_array_equal(r1["features"], r2["features"])
        np.testing.assert_array_equal(r1["visits"], r2["visits"])


@pytest.mark.parametrize("cluster", ["debug", "local"])
def test_selfplay_through_submitit_gives_the_same_rows(trained, tmp_path, cluster):
    """trainer.executor=submitit: the same jobs, pickled to submitit (in this process, or a local subprocess each:
    the code path a SLURM array task takes), give the rows the in-process run gives."""
    from hybridsa.learn.selfplay import run_jobs, split_seeds

    job, seeds = _tiger_selfplay_job(trained)
    one = run_jobs([{**job, "seeds": seeds}], 0)[0]
    sub = run_jobs(
        [{**job, "seeds": part} for part in split_seeds(seeds, 2)],
        2,
        executor="submitit",
        submitit={"cluster": cluster, "folder": str(tmp_path / "submitit"), "timeout_min": 5},
    )
    assert one["returns"] == sub[0]["returns"] + sub[1]["returns"]
    for r1, r2 in zip(one["rows"], sub[0]["rows"] + sub[1]["rows"], strict=True):
        np.testing.assert_array_equal(r1["visits"], r2["visits"])
    with pytest.raises(ValueError, match="trainer.submitit.folder"):
        run_jobs([job, job], 2, executor="submitit", submitit={"cluster": "debug"})
    with pytest.raises(ValueError, match="trainer.executor must be one of"):
        run_jobs([job, job], 2, executor="joblib")


def test_steps_to_go_features_span_the_horizon(trained):
    """features.max_togo: null resolves to the problem's horizon (8), so no two steps-to-go share a slot."""
    out, _ = trained
    meta = load_checkpoint(out / "checkpoint.pt")["meta"]
    assert meta["features"]["max_togo"] == meta["max_steps"] == 8


def test_generative_model_falls_back_to_selfplay_targets_or_is_refused_by_name(tmp_path):
    """Tag has only step(): targets=auto trains on self-play targets, targets=exact names what is missing."""
    from hybridsa.learn.trainer import Trainer

    auto = Trainer(compose_train(["domain=tag", "trainer.targets=auto"]), tmp_path / "auto")  # builds; exact skipped
    assert auto.solver is None and len(auto.buffer) == 0
    with pytest.raises(ValueError, match="generative.*expected_reward"):
        Trainer(compose_train(["domain=tag", "trainer.targets=exact"]), tmp_path / "exact")
