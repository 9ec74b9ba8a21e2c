"""kill -9 a training run mid-way, resume with trainer.resume=true: the result equals an uninterrupted run."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import torch

from hybridsa.learn.checkpoint import load_checkpoint

REPO = Path(__file__).resolve().parents[2]
TRAIN = [
    sys.executable,
    str(REPO / "train/train.py"),
    "domain=tiger_h8",
    "trainer.iterations=4",
    "trainer.updates_per_iteration=100",
    "trainer.selfplay_episodes=2",
    "trainer.selfplay_budget=20",
    "trainer.eval_episodes=2",
    "trainer.eval_budget=10",
    "trainer.progress=false",
    "trainer.batch_size=32",
    "trainer.buffer_capacity=2000",
]


def test_kill_training_and_resume(tmp_path):
    full, broken = tmp_path / "full", tmp_path / "broken"
    subprocess.run(TRAIN + [f"hydra.run.dir={full}"], check=True, capture_output=True, timeout=300)
    proc = subprocess.Popen(
        TRAIN + [f"hydra.run.dir={broken}"],
        start_new_session=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    t0 = time.time()
    while not (broken / "checkpoints" / "iter_0002.pt").exists():
        assert proc.poll() is None, "training finished before it could be killed"
        assert time.time() - t0 < 240, "no second checkpoint appeared"
        time.sleep(0.01)
    os.killpg(proc.pid, signal.SIGKILL)  # somewhere in iteration 3: mid-update or mid-write
    proc.wait()
    assert not (broken / "checkpoints" / "iter_0004.pt").exists()
    subprocess.run(
        TRAIN + [f"hydra.run.dir={broken}", "trainer.resume=true"], check=True, capture_output=True, timeout=300
    )
    a, b = load_checkpoint(full / "checkpoint.pt"), load_checkpoint(broken / "checkpoint.pt")
    assert a["iteration"] == b["iteration"] == 4
    for k in a["net"]:
        assert torch.equal(a["net"][k], b["net"][k]), k
    assert a["rng"]["numpy"] == b["rng"]["numpy"]
