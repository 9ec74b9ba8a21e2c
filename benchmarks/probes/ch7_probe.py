"""Paired probe of Ch.7 navigation (docs/ch7.md): per-robot return, steps, timeouts, human use, same seeds.

    python benchmarks/probes/ch7_probe.py maps=25 map0=0 eps=2 sims=3000 planners=whittle,bid@3000,oracle [evalseeds=1]

Planners: whittle (Dahiya, prior-mean θ), oracle (Dahiya with the episode's true θ), wfixT (Dahiya with
θ = (T, T)), bid / bidA (bidding, α = 0.99 / A), bidp / bidpA (the same with rescue_value=posterior), @N: N simulations per decision.  Seeds: 1000 * map + e
(independent worlds per map); evalseeds=1 uses the eval loop's seeds e = 0, 1, ... on every map.
Domain ranges (make_navigation_problem's human / robot): human=P_I:0.1:1,Q_II:0.1:1 robot=1:0.3:0.6,2:0.2:0.5."""

import json
import sys
import time

import numpy as np

from hybridsa.domains.navigation import make_navigation_problem
from hybridsa.planners.baselines.policies import PolicyPlanner
from hybridsa.planners.baselines.whittle import WhittlePolicy
from hybridsa.planners.search.bidding import make_bidding_planner
from hybridsa.planners.search.mcts import MCTSSettings
from hybridsa.runs.episodes import run_episode
from hybridsa.types import Budget


class Oracle:
    """Whittle with the TRUE θ (set per episode)."""

    def __init__(self, model):
        self.model = model
        self.theta = None

    def act(self, s, belief=None, rng=None):
        return self.pol.act(s)


class Counting:
    def __init__(self, inner, model):
        self.inner, self.m = inner, model
        self.log = []

    def reset(self):
        self.inner.reset()

    def advance(self, a, o):
        self.inner.advance(a, o)

    def plan(self, s, belief, budget=None, steps_left=None):
        res = self.inner.plan(s, belief, budget, steps_left=steps_left)
        h, _ = self.m.decode(res.action)
        stuck = sum(1 for r, si in zip(self.m.robots, s) if si in r.stuck_states)
        kind = None if h is None else ("rescue" if s[h] in self.m.robots[h].stuck_states else "teleop")
        self.log.append((kind, stuck))
        return res


def main():
    args = dict(a.split("=") for a in sys.argv[1:])
    maps = int(args.get("maps", 10))
    eps = int(args.get("eps", 2))
    sims = int(args.get("sims", 400))
    planners = args.get("planners", "whittle,bid").split(",")
    alpha = float(args.get("alpha", 0.99))
    kind = args.get("kind", "fixed")
    k = int(args.get("k", 4))
    horizon = int(args.get("horizon", 1))
    expl = float(args.get("expl", 5.0))
    human = (
        {k: (float(lo), float(hi)) for k, lo, hi in (x.split(":") for x in args["human"].split(","))}
        if "human" in args
        else None
    )
    robot = (
        {int(k): (float(lo), float(hi)) for k, lo, hi in (x.split(":") for x in args["robot"].split(","))}
        if "robot" in args
        else None
    )
    max_steps = int(args.get("max_steps", 150))
    res = {p: [] for p in planners}
    extra = {p: {"timeouts": 0, "steps": [], "teleop": 0, "rescue": 0, "idle_stuck": 0} for p in planners}
    t0 = time.time()
    for ms in range(int(args.get("map0", 100)), int(args.get("map0", 100)) + maps):
        prob = make_navigation_problem(
            kind=kind, num_robots=k, map_seed=ms, human=human, robot=robot, max_steps=max_steps
        )
        m = prob.model
        for e in range(eps):
            seed = (1000 * ms + e) if args.get("evalseeds") is None else e
            for p in planners:
                psims = int(p.split("@")[1]) if "@" in p else sims
                if p == "whittle":
                    pl = PolicyPlanner(m, WhittlePolicy(m), seed=seed)
                elif p.startswith("wfix"):
                    tv = float(p[4:])
                    pl = PolicyPlanner(m, WhittlePolicy(m, theta=[tv, tv]), seed=seed)
                elif p == "oracle":
                    pl = None
                elif p.startswith("bid"):
                    core = p.split("@")[0]
                    rescue = "posterior" if core.startswith("bidp") else "prior"
                    core = core.replace("bidp", "bid")
                    a = alpha if core == "bid" else float(core[3:])
                    st = MCTSSettings(max_depth=50, exploration=expl, reuse_tree=False, final="q")
                    pl = make_bidding_planner(prob, seed, st, alpha=a, horizon=horizon, rescue_value=rescue)
                if p == "oracle":
                    # the episode's θ: replicate run_episode's draw
                    from hybridsa.types import make_rngs

                    wn, _ = make_rngs(np.random.default_rng([seed, 0]))
                    th = prob.sample_hidden(wn)
                    pl = PolicyPlanner(m, WhittlePolicy(m, theta=th), seed=seed)
                c = Counting(pl, m)
                r = run_episode(prob, c, Budget(psims) if p.startswith("bid") else Budget(1), seed)
                res[p].append(r.ret / k)
                x = extra[p]
                x["timeouts"] += r.failed
                x["steps"].append(r.steps)
                for kd, stuck in c.log:
                    if kd == "teleop":
                        x["teleop"] += 1
                    elif kd == "rescue":
                        x["rescue"] += 1
                    if stuck and kd != "rescue":
                        x["idle_stuck"] += 1
    n = maps * eps
    for p in planners:
        xs = np.array(res[p])
        x = extra[p]
        print(
            f"{p:>10s}: {xs.mean():8.2f} ± {1.96 * xs.std(ddof=1) / np.sqrt(len(xs)):.2f}  timeouts={x['timeouts']} "
            f"steps={np.mean(x['steps']):.1f} teleop/ep={x['teleop'] / n:.1f} rescue/ep={x['rescue'] / n:.1f} "
            f"stuck-but-human-elsewhere/ep={x['idle_stuck'] / n:.1f}"
        )
    for p in planners[1:]:
        d = np.array(res[p]) - np.array(res[planners[0]])
        print(f"  {p} - {planners[0]}: {d.mean():+.2f} ± {1.96 * d.std(ddof=1) / np.sqrt(len(d)):.2f}")
    print(f"[{time.time() - t0:.0f}s]")
    with open(args.get("out", "/tmp/ch7_probe.json"), "w") as f:
        json.dump(res, f)


main()
