import pytest

from tests.eval_modules import load_eval_module

ch5_report = load_eval_module("ch5_tables")


def row(planner, setting, mean, sem, n=10, fail=0.0):
    return {
        "planner": planner,
        "setting": setting,
        "n": n,
        "mean": mean,
        "sem": sem,
        "ci95_low": mean - 2 * sem,
        "ci95_high": mean + 2 * sem,
        "failure_rate": fail,
        "mean_decision_seconds": 0.05,
        "simulations_per_decision": 2000.0,
    }


def test_pooled_hp2_rows_by_hand():
    # two rows of n=2: returns {-10, -12} and {-14, -16}: pooled mean -13, sample sd sqrt(20/3)
    a = row("hp2", {"num_particles": 100}, -11.0, 1.0, n=2)
    b = row("hp2", {"num_particles": 200}, -15.0, 1.0, n=2)
    p = ch5_report._pooled([a, b])
    assert p["n"] == 4 and p["mean"] == pytest.approx(-13.0)
    assert p["sem"] == pytest.approx((20 / 3) ** 0.5 / 2)


def test_seagrid_table_has_seed_column():
    summary = {
        "experiment": "ch5_seagrid",
        "rows": [
            row("hp2", {"budget": 0.05, "num_particles": 100}, -20.0, 0.5),
            row("bamcp_g", {"budget": 0.05, "num_particles": 100}, -25.0, 1.0, fail=0.1),
            row("bamcp_pf", {"budget": 0.05, "num_particles": 300}, -22.0, 0.7),
        ],
    }
    md = ch5_report.seagrid_table(summary)
    assert "| HP²-MDP | — | 0.00 | 20.0 ± 0.50 |" in md and "17.6 ± 0.435" in md
    assert "| BAMCP-G | 100 | 0.10 | 25.0 ± 1.00 |" in md and "| 1.00 | — |" in md
    assert "48.8 ± 2.52" in md


def test_scaling_picks_best_m():
    summary = {
        "rows": [
            row("hp2", {"num_params": 2, "num_particles": 10}, -20.0, 1.0),
            row("bamcp_g", {"num_params": 2, "num_particles": 10}, -25.0, 1.0),
            row("bamcp_g", {"num_params": 2, "num_particles": 100}, -21.0, 1.0),
        ]
    }
    best = ch5_report.scaling_rows(summary)[2]
    assert best["bamcp_g"][0] == 100 and "bamcp_pf" not in best
    times = ch5_report.update_times([1, 3], [10], steps=5, repeats=1, runs=2)
    assert set(times) == {(n, b, m) for n in (1, 3) for b, m in (("hp2", None), ("bamcp_g", 10), ("bamcp_pf", 10))}
    assert all(t > 0 and e >= 0 for t, e in times.values())
    assert times[(1, "hp2", None)][1] == 0.0  # the exact belief is its own reference


def test_paired_differences_by_hand():
    s = '{"budget":0.05,"num_particles":10}'
    rows = [{"planner": "hp2", "setting": s, "seed": i, "return": r} for i, r in enumerate([-10.0, -12.0, -14.0])]
    rows += [{"planner": "bamcp_g", "setting": s, "seed": i, "return": r} for i, r in enumerate([-11.0, -15.0, -14.0])]
    md = ch5_report.paired_table(rows)
    # differences (hp2 return - particle return) = 1, 3, 0: mean 1.33, sd 1.528, s.e. 0.882
    assert "| BAMCP-G | 10 | 3 | +1.33 ± 0.88 |" in md


def test_hp2_reruns_are_averaged_per_seed():
    # HP² re-run at two M on seeds 0, 1: per-seed means -11 and -13 -> mean -12, s.e. 1 (n = 2 seeds)
    rows = [
        {
            "planner": "hp2",
            "setting": f'{{"num_particles":{m}}}',
            "seed": sd,
            "return": r,
            "failed": False,
            "mean_decision_seconds": 0.05,
            "simulations": 100.0,
        }
        for m, sd, r in ((10, 0, -10.0), (20, 0, -12.0), (10, 1, -13.0), (20, 1, -13.0))
    ]
    out = ch5_report.by_seed(rows)
    assert out["n"] == 2 and out["mean"] == pytest.approx(-12.0) and out["sem"] == pytest.approx(1.0)
    assert out["reruns"] == 2


def _ep(planner, seed, ret, setting='{"budget":0.05}', failed=False, sims=1000.0):
    return {
        "planner": planner,
        "setting": setting,
        "seed": seed,
        "return": str(ret),
        "failed": str(failed),
        "steps": "10",
        "mean_decision_seconds": "0.05",
        "update_seconds": "0.001",
        "sampling_seconds": "0.002",
        "simulations": str(sims),
        "deprivations": "0",
    }


def test_field_tables_pair_by_seed_and_split_settings():
    assert ch5_report.split_name("bamcp_g_thesis_M300") == ("bamcp_g_thesis", 300)
    assert ch5_report.split_name("hp2") == ("hp2", None)
    rows = [_ep("hp2", i, r) for i, r in enumerate([-10.0, -12.0, -14.0])]
    rows += [
        _ep("bamcp_g_thesis_M100", i, r, failed=f)
        for i, (r, f) in enumerate([(-11.0, True), (-15.0, False), (-14.0, False)])
    ]
    rows += [_ep("theta_blind", i, r, setting="{}", sims=0.0) for i, r in enumerate([-20.0, -20.0, -20.0])]
    (p,) = ch5_report.field_paired(rows)
    # particle cost - HP² cost = 1, 3, 0: mean 1.33, s.e. 0.882; failure rate 1/3 - 0
    assert p["planner"] == "bamcp_g_thesis_M100" and p["M"] == 100 and p["pairs"] == 3
    assert p["mean"] == pytest.approx(4 / 3) and p["sem"] == pytest.approx(0.8819, abs=1e-4)
    assert p["failure_diff"] == pytest.approx(1 / 3)
    md = ch5_report.field_table(rows)
    assert "| BAMCP-G (thesis) | 100 | 3 | +1.33 ± 0.88 |" in md
    assert "| HP²-MDP | — | 3 | +8.00 ± 1.15 |" in md  # θ-blind cost 20 - HP² cost 10, 12, 14
    # Two swept settings: one section each, pairs never cross settings.
    two = rows + [dict(r, setting=r["setting"].replace("}", ',"robot_cost":3.2}').replace("{,", "{")) for r in rows]
    md2 = ch5_report.field_table(two)
    assert md2.count("### ") == 2 and "### robot_cost = 3.2" in md2
    assert md2.count("| BAMCP-G (thesis) | 100 | 3 | +1.33 ± 0.88 |") == 2
