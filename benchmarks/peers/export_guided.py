"""Copy the network of a train/train.py run into a small checkpoint for the scoreboard's guided row.

The run's ``checkpoint.pt`` also holds the optimizer, the replay buffer and the held-out set
(megabytes); guided search reads only ``meta`` and ``net``. This keeps those two, plus a ``train``
summary (iterations, wall seconds given on the command line, the last iteration's metrics from
the run's TensorBoard-free log), in the same checksummed format (hybridsa/learn/checkpoint.py).

    PYTHONPATH=. python benchmarks/peers/export_guided.py outputs/train/tiger_60/checkpoint.pt \
        results/standard_problems/guided_tiger60.pt --seconds 412
"""

from __future__ import annotations

import argparse

from hybridsa.learn.checkpoint import load_checkpoint, save_checkpoint


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_checkpoint", help="the run's checkpoint.pt (train/train.py)")
    ap.add_argument("out", help="where to write the small checkpoint")
    ap.add_argument("--seconds", type=float, required=True, help="measured wall time of the training run")
    args = ap.parse_args(argv)
    pl = load_checkpoint(args.run_checkpoint)
    if not pl.get("trained"):
        raise SystemExit(f"{args.run_checkpoint}: the run finished no training iteration (trained=False)")
    tc = pl["config"]["trainer"]
    train = {
        "iterations": pl["iteration"],
        "seconds": args.seconds,
        "trainer": {
            k: tc[k]
            for k in (
                "targets",
                "selfplay_episodes",
                "selfplay_budget",
                "updates_per_iteration",
                "batch_size",
                "lr",
                "search",
                "backend",
            )
            if k in tc
        },
        "net": pl["config"]["net"],
    }
    save_checkpoint(args.out, {"meta": pl["meta"], "net": pl["net"], "train": train})
    print(f"wrote {args.out}: {train}")


if __name__ == "__main__":
    main()
