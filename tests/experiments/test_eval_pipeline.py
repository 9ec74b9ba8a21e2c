import json
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from hydra.errors import ConfigCompositionException

from hybridsa.experiments.config import register_configs
from hybridsa.experiments.results import EpisodesFile
from hybridsa.experiments.run import run
from hybridsa.runs.build_planner import build_planner

CONF = str(Path(__file__).resolve().parents[2] / "conf")
register_configs()


def compose_eval(overrides=()):
    with initialize_config_dir(version_base="1.3", config_dir=CONF):
        return compose("eval", overrides=list(overrides))


QUICK = ["eval.episodes=3", "planner.budget=[20,50]", "eval.progress=false"]


def test_every_domain_and_experiment_config_instantiates():
    """Every domain builds a Problem; every experiment builds all its planners on its domain."""
    from hydra.utils import instantiate
    from omegaconf import OmegaConf

    built: dict = {}  # one Problem per distinct factory config: SeaGrid and the nav maps take seconds to build

    def problem_of(factory):
        key = OmegaConf.to_yaml(factory, resolve=True)
        if key not in built:
            built[key] = instantiate(factory)
        return built[key]

    def with_file(overrides):
        """The config; a domain that reads the user's .pomdp file (pomdp_file) gets the bundled Tiger file."""
        cfg = compose_eval(overrides)
        if OmegaConf.is_missing(cfg.domain.factory, "path"):
            cfg = compose_eval([*overrides, "domain.factory.path=bundled:tiger.pomdp"])
        return cfg

    for domain in sorted(p.stem for p in Path(CONF, "domain").glob("*.yaml")):
        problem = problem_of(with_file([f"domain={domain}"]).domain.factory)
        assert problem.max_steps >= 1, domain
    for exp in sorted(p.stem for p in Path(CONF, "experiment").glob("*.yaml")):
        cfg = with_file([f"experiment={exp}"])
        assert cfg.experiment.name
        problem = problem_of(cfg.domain.factory)
        for pcfg in [cfg.planner, *cfg.baselines.values()]:
            # guided planners load their checkpoint at the first plan, so they build without one
            assert hasattr(build_planner(pcfg, problem, seed=0), "plan"), (exp, pcfg.name)


def test_smoke_run_writes_results_and_resumes(tmp_path):
    cfg = compose_eval(QUICK)
    summary = run(cfg, tmp_path)
    rows = {(r["planner"], json.dumps(r["setting"], sort_keys=True)): r for r in summary["rows"]}
    assert set(rows) == {
        ("pomcp", '{"budget": 20}'),
        ("pomcp", '{"budget": 50}'),
        ("random", "{}"),
        ("listen_twice", "{}"),
        ("exact", "{}"),
    }
    for r in summary["rows"]:
        assert r["n"] == 3 and r["ci95_low"] <= r["mean"] <= r["ci95_high"]
    on_disk = json.loads((tmp_path / "summary.json").read_text())
    assert on_disk["rows"] == json.loads(json.dumps(summary["rows"]))
    assert (tmp_path / "tiger.png").stat().st_size > 1000
    text = (tmp_path / "episodes.csv").read_text()
    assert text.count("\n") == 1 + 5 * 3
    ref = on_disk["reference"][0]["value"]  # the exact V* of 10-step Tiger, and regret per row
    assert all(r["regret"] == pytest.approx(ref - r["mean"]) for r in on_disk["rows"])
    # Resume: nothing new runs, the file is unchanged.
    run(cfg, tmp_path)
    assert (tmp_path / "episodes.csv").read_text() == text


def test_interrupted_run_resumes_to_identical_rows(tmp_path):
    cfg = compose_eval(QUICK)
    full = tmp_path / "full"
    run(cfg, full)
    part = tmp_path / "part"
    part.mkdir()
    lines = (full / "episodes.csv").read_text().splitlines(keepends=True)
    # Keep 5 whole rows plus half of the sixth, as a killed run would leave them.
    (part / "episodes.csv").write_text("".join(lines[:6]) + lines[6][: len(lines[6]) // 2])
    run(cfg, part)

    def key_rows(p):
        rows = EpisodesFile(p / "episodes.csv").rows
        return sorted((r["planner"], r["setting"], r["seed"], r["return"], r["steps"]) for r in rows)

    assert key_rows(part) == key_rows(full)


def test_same_seed_same_results(tmp_path):
    cfg = compose_eval(QUICK)
    a = run(cfg, tmp_path / "a")
    b = run(cfg, tmp_path / "b")
    assert [r["mean"] for r in a["rows"]] == [r["mean"] for r in b["rows"]]


def test_bad_overrides_fail_with_the_key_named():
    with pytest.raises(ConfigCompositionException) as err:
        compose_eval(["planner.settings.max_depth=abc"])
    assert "max_depth" in str(err.value.__cause__ or err.value)
    with pytest.raises(ConfigCompositionException, match="no_such_key"):
        compose_eval(["planner.settings.no_such_key=1"])
    with pytest.raises(ConfigCompositionException, match="nope"):
        compose_eval(["planner=nope"])


def test_foreign_csv_is_refused(tmp_path):
    (tmp_path / "episodes.csv").write_text("a,b\n1,2\n")
    with pytest.raises(ValueError, match="header differs"):
        EpisodesFile(tmp_path / "episodes.csv")


def test_main_planner_without_budget_is_refused(tmp_path):
    cfg = compose_eval(["planner.budget=null", "eval.episodes=1"])
    with pytest.raises(ValueError, match="needs a budget"):
        run(cfg, tmp_path)


def test_parallel_workers_give_the_same_rows(tmp_path):
    serial = run(compose_eval(QUICK), tmp_path / "serial")
    parallel = run(compose_eval(QUICK + ["eval.workers=2"]), tmp_path / "parallel")

    def stats(summary):  # everything but wall time
        return [
            {k: v for k, v in r.items() if not k.endswith("seconds_per_decision") and k != "mean_decision_seconds"}
            for r in summary["rows"]
        ]

    assert stats(serial) == stats(parallel)

    def key_rows(p):
        return sorted((r["planner"], r["setting"], r["seed"], r["return"]) for r in EpisodesFile(p).rows)

    assert key_rows(tmp_path / "serial" / "episodes.csv") == key_rows(tmp_path / "parallel" / "episodes.csv")


def test_resume_with_a_different_config_is_refused(tmp_path):
    run(compose_eval(QUICK), tmp_path)
    run(compose_eval(QUICK + ["eval.episodes=4", "planner.budget=[20,50,80]"]), tmp_path)  # extends: fine
    with pytest.raises(ValueError, match=r"(?s)different config.*-    exploration: 400.0\n\+    exploration: 3.0"):
        run(compose_eval(QUICK + ["planner.settings.exploration=3.0"]), tmp_path)


def test_seed_per_setting_gives_each_setting_its_own_worlds():
    from hybridsa.runs.seeds import eval_episode_seed as episode_seed

    assert episode_seed(0, 3) == 3  # default: the same seeds in every setting
    a, b = episode_seed(0, 3, {"map_seed": 1}), episode_seed(0, 3, {"map_seed": 2})
    assert a != b and a == episode_seed(0, 3, {"map_seed": 1})
    assert len({episode_seed(0, i, {"map_seed": 1}) for i in range(1000)}) == 1000


def test_interleave_runs_seed_by_seed_with_the_same_rows(tmp_path):
    cfg = compose_eval(QUICK)
    run(cfg, tmp_path / "planner_major")
    run(compose_eval([*QUICK, "eval.interleave=true"]), tmp_path / "seed_major")
    rows = EpisodesFile(tmp_path / "seed_major" / "episodes.csv").rows
    seeds = [r["seed"] for r in rows]
    assert seeds == sorted(seeds) and len(set(seeds)) == 3  # every planner on seed i before seed i + 1
    assert [r["planner"] for r in rows[:5]] != [rows[0]["planner"]] * 5

    def key_rows(p):
        return sorted(
            (r["planner"], r["setting"], r["seed"], r["return"], r["steps"])
            for r in EpisodesFile(p / "episodes.csv").rows
        )

    assert key_rows(tmp_path / "seed_major") == key_rows(tmp_path / "planner_major")
