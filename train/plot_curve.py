"""Plot a training run's per-iteration curve from its ``metrics.jsonl`` (the trainer writes it next to tb/).

    python train/plot_curve.py RUN_DIR OUT_STEM [--title TEXT] [--command TEXT]

Writes ``OUT_STEM.png`` (return with the paired exact return, regret with its paired 95 % interval,
value RMSE against exact; where the domain has no exact value, the training losses and the search speed) and ``OUT_STEM.json`` (the per-iteration numbers shown, plus the command).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

KEYS = [
    "eval/return_mean",
    "eval/return_sem",
    "eval/exact_return_mean",
    "eval/exact_value",
    "eval/regret_paired",
    "eval/regret_paired_ci95",
    "eval/regret_vs_vstar",
    "value_error/heldout_rmse",
    "value_error/table_rmse",
    "policy/heldout_greedy_optimal",
    "selfplay/return_mean",
    "loss/value",
    "loss/policy",
    "search/simulations_per_s",
    "time/iteration_s",
]


def load(run_dir: Path) -> list[dict]:
    path = run_dir / "metrics.jsonl"
    if not path.is_file():
        raise SystemExit(f"{path} does not exist (a run of train/train.py writes it)")
    return [json.loads(ln) for ln in path.read_text().splitlines() if ln.strip()]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("out_stem", type=Path)
    ap.add_argument("--title", default="")
    ap.add_argument("--command", default="")
    a = ap.parse_args()
    rows = load(a.run_dir)
    it = [r["iteration"] for r in rows]

    def col(k):
        return [r.get(k, float("nan")) for r in rows]

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 3, figsize=(14, 4))
    ret, sem = col("eval/return_mean"), col("eval/return_sem")
    ax[0].errorbar(it, ret, yerr=[1.96 * s for s in sem], fmt="o-", ms=3, label="guided search")
    if any("eval/exact_value" in r for r in rows):
        ax[0].plot(it, col("eval/exact_return_mean"), "k--", label="exact policy, same worlds")
        ax[0].plot(it, col("eval/exact_value"), "k:", label="V*")
    ax[0].set(xlabel="iteration", ylabel="mean discounted return", title="return")
    ax[0].legend(fontsize=8)

    def has(k):
        return any(k in r for r in rows)

    if has("eval/regret_paired"):
        reg, half = col("eval/regret_paired"), col("eval/regret_paired_ci95")
        ax[1].errorbar(it, reg, yerr=half, fmt="o-", ms=3, label="paired regret vs exact (95 % CI)")
        ax[1].axhline(0, color="k", lw=0.8)
        v = abs(rows[-1].get("eval/exact_value", float("nan")))
        ax[1].axhline(0.02 * v, color="g", ls="--", lw=0.8, label="2 % of |V*|")
        ax[1].set(xlabel="iteration", ylabel="regret", title="regret")
    else:  # no exact value for this domain: what the trainer does measure
        ax[1].plot(it, col("loss/value"), "o-", ms=3, label="value loss (normalised targets)")
        ax[1].plot(it, col("loss/policy"), "s-", ms=3, label="policy loss")
        ax[1].set(xlabel="iteration", ylabel="training loss", title="losses (no exact value here)", yscale="log")
    ax[1].legend(fontsize=8)
    if has("value_error/heldout_rmse"):
        ax[2].plot(it, col("value_error/heldout_rmse"), "o-", ms=3, label="held-out beliefs")
        ax[2].plot(it, col("value_error/table_rmse"), "s-", ms=3, label="whole exact table")
        ax[2].set(xlabel="iteration", ylabel="RMSE of V against exact", title="value error", yscale="log")
    else:
        ax[2].plot(it, col("search/simulations_per_s"), "o-", ms=3, label="self-play search")
        ax[2].set(xlabel="iteration", ylabel="simulations per second", title="search speed (no exact value here)")
    ax[2].legend(fontsize=8)
    if a.title:
        fig.suptitle(a.title)
    fig.tight_layout()
    a.out_stem.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(a.out_stem.with_suffix(".png"), dpi=110)
    out = {
        "command": a.command,
        "run_dir": str(a.run_dir),
        "iterations": [{"iteration": r["iteration"], **{k: r[k] for k in KEYS if k in r}} for r in rows],
    }
    a.out_stem.with_suffix(".json").write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {a.out_stem.with_suffix('.png')} and {a.out_stem.with_suffix('.json')}")


if __name__ == "__main__":
    main()
