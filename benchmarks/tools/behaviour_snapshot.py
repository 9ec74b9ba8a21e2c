"""Episode rows of fixed seeded runs, for checking that a refactor changes no behaviour.

Each case is an eval experiment with simulation budgets (seconds budgets are not reproducible)
and a few episodes. ``--write`` stores the rows (every episodes.csv column except the times) in
tests/data/behaviour/<case>.csv; without it the rows are recomputed and compared, and the script
exits 1 naming the first differing row. tests/experiments/test_behaviour_snapshot.py runs the
quick cases in CI.

    python benchmarks/tools/behaviour_snapshot.py            # compare all cases
    python benchmarks/tools/behaviour_snapshot.py --write    # record them (before a refactor)
"""

from __future__ import annotations

import argparse
import csv
import subprocess
import sys
import tempfile
from pathlib import Path

from hybridsa.experiments.repo import REPO_ROOT

ROOT = REPO_ROOT
DATA = ROOT / "tests" / "data" / "behaviour"
TIME_COLUMNS = ("mean_decision_seconds",)

# case -> eval overrides (simulation budgets only: a seconds budget depends on the machine). The
# rows were recorded on the Python engine, so every case runs with backend=python (the compiled
# back end draws other random numbers: it is held to the Python one by statistical tests,
# tests/planners/test_compiled_equivalence.py).
CASES: dict[str, list[str]] = {
    "tiger": ["experiment=tiger", "eval.episodes=8", "planner.budget=[10,100]"],
    "uav_h12": ["experiment=regret_uav_h12", "eval.episodes=3", "planner.budget=[50]"],
    "seq_2x3": ["experiment=regret_seq_2x3", "eval.episodes=6", "planner.budget=[50]"],
    "seq_2x3_bidding": [
        "experiment=ch7_seq_alpha",
        "domain=seq_2x3",
        "eval.episodes=3",
        "planner.budget=60",
        "experiment.sweep={planner.factory.alpha:[0.5]}",
    ],
    "grid5": [
        "experiment=ch5_grid5",
        "eval.episodes=2",
        "planner.budget=60",
        "experiment.sweep={baselines.bamcp_g.belief.num_particles:[20]}",
    ],
    "nav_fixed": [
        "experiment=ch7_nav_fixed",
        "eval.episodes=1",
        "planner.budget=40",
        "experiment.sweep={domain.factory.map_seed:[0,1]}",
    ],
    "uav_continuous": [
        "experiment=ch6_uav",
        "eval.episodes=1",
        "planner.budget=40",
        "experiment.sweep={domain.factory.n_t:[3]}",
    ],
}

# cases that first train a small net: (train overrides, eval overrides); "{ckpt}" is its checkpoint.
TRAINED_CASES: dict[str, tuple[list[str], list[str]]] = {
    "tiger_guided": (
        [
            "trainer.iterations=2",
            "trainer.updates_per_iteration=40",
            "trainer.eval_episodes=2",
            "trainer.selfplay_episodes=4",
            "features.max_togo=16",
            "trainer.backend=python",
        ],
        [
            "experiment=guided_vs_pure",
            "eval.episodes=4",
            "planner.budget=[10,30]",
            "baselines.pomcp.budget=[30]",
            "checkpoint={ckpt}",
        ],
    ),
}


def run_case(name: str) -> list[dict]:
    """Run one case through the public entry point (eval/evaluate.py) in a temporary directory.

    Returns:
        the episodes.csv rows without the time columns, sorted by (planner, setting, seed).
    """
    with tempfile.TemporaryDirectory() as tmp:
        if name in TRAINED_CASES:
            train, overrides = TRAINED_CASES[name]
            ckpt = Path(tmp) / "train" / "checkpoint.pt"
            subprocess.run(
                [
                    sys.executable,
                    str(ROOT / "train" / "train.py"),
                    *train,
                    "trainer.progress=false",
                    f"hydra.run.dir={ckpt.parent}",
                ],
                check=True,
                cwd=tmp,
                stdout=subprocess.DEVNULL,
            )
            overrides = [o.format(ckpt=ckpt) for o in overrides]
        else:
            overrides = CASES[name]
        cmd = [
            sys.executable,
            str(ROOT / "eval" / "evaluate.py"),
            *overrides,
            "eval.progress=false",
            "backend=python",
            f"hydra.run.dir={tmp}",
        ]
        subprocess.run(cmd, check=True, cwd=tmp, stdout=subprocess.DEVNULL)
        with open(Path(tmp) / "episodes.csv", newline="") as f:
            rows = [{k: v for k, v in r.items() if k not in TIME_COLUMNS} for r in csv.DictReader(f)]
    return sorted(rows, key=lambda r: (r["planner"], r["setting"], int(r["seed"])))


def read_case(name: str) -> list[dict]:
    with open(DATA / f"{name}.csv", newline="") as f:
        return list(csv.DictReader(f))


def write_case(name: str, rows: list[dict]) -> None:
    DATA.mkdir(parents=True, exist_ok=True)
    with open(DATA / f"{name}.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def first_difference(expected: list[dict], got: list[dict]) -> str | None:
    """A description of the first recorded row that is missing or differs, or None.

    Rows are matched by (planner, setting, seed); rows of planners added since the recording are
    not compared, and columns added since are ignored.
    """
    key = lambda r: (r["planner"], r["setting"], r["seed"])
    new = {key(g): g for g in got}
    for e in expected:
        g = new.get(key(e))
        if g is None:
            return f"row {e['planner']} {e['setting']} seed {e['seed']}: missing"
        keys = [k for k in e if e.get(k) != g.get(k)]
        if keys:
            return f"row {e['planner']} {e['setting']} seed {e['seed']}: " + ", ".join(
                f"{k} {g.get(k)!r} != recorded {e[k]!r}" for k in keys
            )
    return None


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help="record the rows instead of comparing")
    ap.add_argument("cases", nargs="*", default=[*CASES, *TRAINED_CASES])
    args = ap.parse_args(argv)
    bad = 0
    for name in args.cases:
        rows = run_case(name)
        if args.write:
            write_case(name, rows)
            print(f"{name}: wrote {len(rows)} rows")
            continue
        diff = first_difference(read_case(name), rows)
        print(f"{name}: {'same ' + str(len(rows)) + ' rows' if diff is None else 'DIFFERS: ' + diff}")
        bad += diff is not None
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
