"""Train the PPO baseline of the scoreboard (hybridsa.envs.ppo) on one standard problem.

    PYTHONPATH=. nice -n 10 python benchmarks/peers/train_ppo.py --domain tiger60 --frames 40000

Writes ``results/standard_problems/ppo_<domain>.pt`` (atomic, checksummed checkpoint) and
``ppo_<domain>_train.json`` (config, frames, wall seconds, mean reward per step of each batch).
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import torch

from hybridsa.envs.ppo import PPOConfig, train_ppo
from hybridsa.experiments.scoreboard import DOMAINS, OUT


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--domain", choices=list(DOMAINS), required=True)
    ap.add_argument("--frames", type=int, default=40_000)
    ap.add_argument("--n-envs", type=int, default=16)
    ap.add_argument("--frames-per-batch", type=int, default=2048)
    ap.add_argument("--entropy", type=float, default=0.01)
    ap.add_argument("--lr", type=float, default=3e-4)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    torch.set_num_threads(1)
    problem = DOMAINS[args.domain][0]()
    cfg = PPOConfig(
        frames=args.frames,
        frames_per_batch=args.frames_per_batch,
        n_envs=args.n_envs,
        minibatch=256,
        entropy=args.entropy,
        lr=args.lr,
    )
    path = OUT / f"ppo_{args.domain}.pt"
    payload = train_ppo(problem, cfg, seed=args.seed, path=path)
    rec = {
        "domain": args.domain,
        "command": " ".join(["python"] + sys.argv),
        "config": payload["config"],
        "date_utc": time.strftime("%Y-%m-%d %H:%M", time.gmtime()),
        **payload["train"],
    }
    (OUT / f"ppo_{args.domain}_train.json").write_text(json.dumps(rec, indent=1))
    print(f"wrote {path}: {rec['frames']} frames in {rec['seconds']:.0f} s")


if __name__ == "__main__":
    main()
