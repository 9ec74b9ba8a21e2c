"""The feature vector of every belief family, per domain: its parts and their widths (docs/learned/features.md).

    python benchmarks/tools/feature_layouts.py [DOMAIN ...]

For each domain config it builds the problem and the :class:`~hybridsa.learn.features.FeatureEncoder`
the trainer would (max_togo = the horizon, or the given search depth for goal problems) and prints
``[state (S_f) | belief (B) | togo scalar (1) | togo one-hot (K+1)]`` with the belief type.
"""

from __future__ import annotations

import sys

from hydra.utils import instantiate
from omegaconf import OmegaConf

from hybridsa.learn.features import FeatureEncoder, FeatureSpec

DEFAULT = {
    "tiger": 10,
    "uav_h12": 12,
    "grid5": 40,
    "seagrid_strait": 40,
    "sa_simplex": 18,
    "seq_3x10": 10,
    "uav_continuous": 40,
    "uav_continuous_ba": 40,
}


def layout(domain: str, togo: int) -> dict:
    prob = instantiate(OmegaConf.load(f"conf/domain/{domain}.yaml").factory)
    enc = FeatureEncoder(prob.model, prob.prior, FeatureSpec(max_togo=togo), prob.initial_state)
    return {
        "domain": domain,
        "belief": type(prob.prior).__name__,
        "state": enc.state_size,
        "belief_width": enc.belief_size,
        "togo": 2 + togo,
        "total": enc.size,
    }


def main(argv: list[str]) -> int:
    names = argv or list(DEFAULT)
    print("| domain | belief type | state S_f | belief B | steps to go | D |")
    print("| --- | --- | --- | --- | --- | --- |")
    for d in names:
        r = layout(d, DEFAULT.get(d, 16))
        print(f"| {d} | {r['belief']} | {r['state']} | {r['belief_width']} | {r['togo']} | {r['total']} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
