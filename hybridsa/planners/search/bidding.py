"""The bidding system for one shared uncertain human (seed Ch.7 §5, eqs. 6-9).

At every decision each unfinished robot i runs BAMCP — the one MCTS engine — on its own
single-robot SA model ``M_SA^i`` with root samples from the *shared* posterior over the human's
θ, and bids (eq. 6)

    Bid_i(s) = max_{a_h} Q_i(s, h, a_h) - max_{a_i} Q_i(s, h, a_i).

The controller gives the human to the highest positive bid (ties: the lowest index, as the seed
does); that robot executes its best human action, the others their best robot action.  The
episode runner then updates the shared PolynomialBelief with the joint outcome — only the human
robot's factor depends on θ, so that is the human's outcome.

Two changes to plain BAMCP (§5.2), both inside :class:`BonusModel`, the search model of one robot:

* **short horizon** (§5.2.1): a simulation stops after ``horizon`` steps and collects the
  autonomy-only value ``V_i(s)`` (value iteration on ``M_i``) there;
* **variance bonus** (eq. 7): the reward of action a at tree history h is
  ``(1 - α) R(s, a) + α (var(θ|h) - Σ_s' P(s'|h, a) var(θ|h, a, s'))``, with the closed-form
  posterior variance (eq. 9: PolynomialBelief.var / variance_after, summed over θ's components).
  The history of human outcomes inside the search is part of the search state, so the bonus is a
  deterministic, cached function of ``(h, s, a)``; robot actions leave θ's posterior unchanged and
  get no bonus.  ``V_i`` is weighted by ``(1 - α)`` like every environment reward, so
  ``Q_new = (1 - α) Q_env + α Q_info`` throughout.

Robots' searches are independent: with ``parallel=True`` they run in worker processes (fork),
each robot with its own per-decision seed so serial and parallel runs choose alike.

Back ends (``BiddingSettings.backend``): each robot's search runs on the Python engine over
BonusModel, or compiled (hybridsa/planners/search/compiled/bid.py): the search states up to the horizon
are enumerated per bid with this BonusModel's bonuses and values, and a bid kernel runs them.
``PlanResult.info["engine"]`` says which ran.
"""

from __future__ import annotations

import contextlib
import math
import multiprocessing as mp
import time
from dataclasses import dataclass, field, replace

import numpy as np

from hybridsa.beliefs.bernstein import FactoredPoly
from hybridsa.beliefs.polynomial import PolynomialBelief
from hybridsa.models.multirobot import JointSAModel, RobotSA
from hybridsa.planners.search.evaluators import PolicyRollout, RandomRollout
from hybridsa.planners.search.mcts import MCTS, MCTSSettings
from hybridsa.planners.solvers.autonomy import autonomy_policy, autonomy_values, autonomy_values_at
from hybridsa.types import Budget, PlanResult

_NEG = -math.inf


class BonusModel:
    """Robot i's bid-search model: ``M_SA^i`` with the horizon value and the variance bonus.

    Search states are ``(s, steps, hist)``: the robot's state, steps taken in this search and the
    human outcomes ``((s, a, s2), ...)`` observed in it (they fix the node's posterior).

    Args:
        robot: the robot's single-robot SA model.
        alpha: the bonus weight α of eq. 7, in [0, 1].
        horizon: steps per simulation before ``V_i`` is collected.
        expected_rewards: use the θ-conditional expected immediate reward ``Σ_s' T_θ(s,a,s') r``
            and, at the horizon, ``Σ_s' T_θ(s,a,s') V_i(s')`` instead of the sampled ones (same
            expectation given θ, much less noise in Q and so in the bids).
        rescue_value: how ``V_i`` values states only the human can leave (navigation fail states):
            "prior" — the human's rescue at the prior-mean θ, fixed; "posterior" — at the mean of
            the search's root posterior, recomputed when it moves.  With "prior", a human who
            turns out poor at rescues makes a stuck robot's bid ``-0.75 + 2.75 P̂/P̄`` negative:
            nobody asks for the only help that can free it (docs/ch7.md).
    """

    def __init__(
        self, robot: RobotSA, alpha: float, horizon: int, expected_rewards: bool = True, rescue_value: str = "prior"
    ):
        if rescue_value not in ("prior", "posterior"):
            raise ValueError(f"rescue_value must be 'prior' or 'posterior', got {rescue_value!r}")
        if not 0.0 <= alpha <= 1.0:
            raise ValueError(f"alpha must lie in [0, 1], got {alpha}")
        if horizon < 1:
            raise ValueError(f"horizon must be >= 1, got {horizon}")
        self.robot, self.alpha, self.horizon, self.expected_rewards = (
            robot,
            float(alpha),
            int(horizon),
            expected_rewards,
        )
        m = robot.model
        self.num_actions, self.discount = m.num_actions, m.discount
        self._step, self._actions = m.step, m.actions
        self._V = self._V_prior = ((1.0 - self.alpha) * autonomy_values(robot)).tolist()
        self._rescue_posterior = rescue_value == "posterior" and bool(robot.stuck_states)
        self._V_at: dict = {}  # rounded posterior mean -> (1 - α) V_i with rescues at that mean
        self._human = robot.num_auto
        # Per (s, a): outcomes with their full rewards, for the θ-conditional expected reward.
        self._outs = {
            (s, a): [(s2, m.R[s, a] + m.outcome_rewards.get((s, a, s2), 0.0)) for s2 in row]
            for (s, a), row in m.rows.items()
        }
        self._beliefs: dict = {}
        self._bonus: dict = {}
        self.set_root(None)

    def set_root(self, belief: PolynomialBelief | None) -> None:
        """Start a new search from ``belief``.

        Posteriors and bonuses are cached under the root's canonical ``key()``: the shared
        posterior depends only on the human's outcome counts, so later decisions (and the other
        robots' searches in the same process) meet the same roots again and pay nothing.
        """
        self._root = None if belief is None else belief.key()
        if self._rescue_posterior:
            self._V = self._V_prior if belief is None else self._rescue_values(belief)
        if belief is not None and (self._root, ()) not in self._beliefs:
            if len(self._beliefs) > 50_000:  # bound the memory of very long runs
                self._beliefs.clear()
                self._bonus.clear()
            self._beliefs[(self._root, ())] = belief

    def _rescue_values(self, belief: PolynomialBelief) -> list:
        """(1 - α) V_i with the human's rescues at ``belief``'s mean (rounded to 1e-3 for the cache).

        The mean is the right summary: a rescue probability linear in θ has E[P(θ)] = P(E[θ]).
        """
        key = tuple(np.round(belief.mean(), 3))
        V = self._V_at.get(key)
        if V is None:
            V = self._V_at[key] = ((1.0 - self.alpha) * autonomy_values_at(self.robot, key)).tolist()
        return V

    def root(self, s: int) -> tuple:
        return (s, 0, ())

    def actions(self, st):
        return self._actions(st[0])

    def belief_at(self, hist: tuple) -> PolynomialBelief:
        """The shared posterior updated with the search's human outcomes ``hist``."""
        b = self._beliefs.get((self._root, hist))
        if b is None:
            s, a, s2 = hist[-1]
            b = self.belief_at(hist[:-1]).condition(self.robot.model.likelihood(s, a, s2))
            self._beliefs[(self._root, hist)] = b
        return b

    def bonus(self, hist: tuple, s: int, a: int) -> float:
        """``var(θ|h) - E[var(θ|h, a, s')]`` summed over θ's components (eqs. 7, 9); 0 for robot actions."""
        key = (self._root, hist, s, a)
        v = self._bonus.get(key)
        if v is None:
            if a < self._human:
                v = 0.0
            else:
                b = self.belief_at(hist)
                liks = [self.robot.model.likelihood(s, a, s2) for s2 in self.robot.model.rows[(s, a)]]
                v = float(b.var().sum() - b.variance_after(liks).sum())
            self._bonus[key] = v
        return v

    def step(self, st, theta, a, rng):
        s, d, hist = st
        s2, _, r, done, _ = self._step(s, theta, a, rng)
        d += 1
        last = not done and d >= self.horizon
        alpha = self.alpha
        if self.expected_rewards:
            outs = self.robot.model.outcome_probs(s, a, theta)
            r = sum(outs[o] * rr for o, rr in self._outs[(s, a)])
        if a >= self._human:
            r = (1.0 - alpha) * r + alpha * self.bonus(hist, s, a) if alpha else r
            hist = hist + ((s, a, s2),)
        elif alpha:
            r = (1.0 - alpha) * r
        if last:
            V = self._V
            # Rao-Blackwellised horizon value: E_θ[V(s')] rather than V of the sampled s'.
            r += sum(p * V[o] for o, p in outs.items()) if self.expected_rewards else V[s2]
            done = True
        st2 = (s2, d, hist)
        return st2, theta, r, done, st2


@dataclass
class BiddingSettings:
    """Settings of the bidding system (mirrored by conf/planner/bidding*.yaml).

    Attributes:
        alpha: variance-bonus weight α (eq. 7).
        horizon: each robot's planning horizon (steps) before ``V_i``.
        search: the engine's settings for each robot's BAMCP (seed and budget defaults).
        expected_rewards: see :class:`BonusModel`.
        rollout: leaf rollouts inside the horizon: "autonomy" (the robot's autonomy-only optimal
            action, then V_i: what the robot does without the human) or "random" (uniform).
        parallel: run the robots' searches in worker processes.
        workers: number of worker processes (parallel only).
        rescue_value: "prior" or "posterior" (see :class:`BonusModel`).
        backend: each robot's search engine: "python" (the reference), "compiled" (the numba
            bid kernel, hybridsa/planners/search/compiled/bid.py; refuses a search it cannot lower) or
            "auto" (compiled where it lowers and numba is installed, else Python).
    """

    alpha: float = 0.5
    horizon: int = 2
    search: MCTSSettings = field(default_factory=lambda: MCTSSettings(max_depth=50, reuse_tree=False))
    expected_rewards: bool = True
    rollout: str = "autonomy"
    parallel: bool = False
    workers: int = 2
    rescue_value: str = "prior"
    backend: str = "auto"

    def __post_init__(self):
        if self.backend not in ("auto", "python", "compiled"):
            raise ValueError(f"backend must be 'auto', 'python' or 'compiled', got {self.backend!r}")


def _robot_budget(budget: Budget, share: float) -> Budget:
    sims = None if budget.simulations is None else max(1, int(budget.simulations * share))
    secs = None if budget.seconds is None else budget.seconds * share
    return Budget(sims, secs)


def _search(planner: BiddingPlanner, i: int, s_i: int, belief, budget: Budget, horizon: int, seed: int):
    """One robot's BAMCP from ``(s_i, belief)``: returns (q over its SA actions, visits, sims, seconds, engine)."""
    bm = planner.bonus_models[i]
    bm.set_root(belief)
    # The exploration constant is given in environment-reward units: eq. 7 scales those by 1 - α.
    base = planner.settings.search
    st = replace(
        base,
        seed=seed,
        reuse_tree=False,
        max_depth=max(base.max_depth, horizon),
        exploration=base.exploration * max(1.0 - bm.alpha, 0.05),
    )
    autonomy = planner.settings.rollout == "autonomy"
    if planner.settings.backend != "python":
        res = _compiled_search(planner, bm, i, s_i, belief, budget, horizon, st, autonomy)
        if res is not None:
            return res.q_values, res.visits, res.simulations, res.seconds, "compiled"
    if autonomy:
        route = autonomy_policy(planner.model.robots[i]).tolist()
        evaluator = PolicyRollout(lambda st_, x, rng: route[st_[0]])
    else:
        evaluator = RandomRollout()
    res = MCTS(bm, st, evaluator=evaluator).plan(bm.root(s_i), belief, budget, steps_left=horizon)
    return res.q_values, res.visits, res.simulations, res.seconds, "python"


def _compiled_search(planner, bm, i, s_i, belief, budget, horizon, st, autonomy):
    """The same search on the compiled bid kernel, or None where it does not lower (auto only)."""
    strict = planner.settings.backend == "compiled"
    try:
        from hybridsa.planners.search.compiled.bid import CompiledBidSearch, lower_bid_search  # numba: only here
    except ImportError as err:
        if strict:
            raise ValueError(f"bidding backend 'compiled' needs numba ({err})") from err
        return None
    route = autonomy_policy(planner.model.robots[i]) if autonomy else None
    t0 = time.perf_counter()
    search = lower_bid_search(bm, s_i, route)
    if search is None:
        if strict:
            raise ValueError(
                f"bidding backend 'compiled': robot {i}'s search tree at horizon {bm.horizon} "
                "is too large to enumerate; use backend=auto or python"
            )
        return None
    # The enumeration computes the bonuses the Python search computes inside its budget: charge it
    # to a time budget too (the kernel still runs its first batch when nothing is left).
    spent = time.perf_counter() - t0
    if budget.seconds is not None:
        budget = Budget(budget.simulations, max(budget.seconds - spent, 1e-6))
    res = CompiledBidSearch(search, st, bm.expected_rewards, autonomy).plan(0, belief, budget, steps_left=horizon)
    res.seconds += spent
    return res


_WORKER: BiddingPlanner | None = None


def _worker_init(planner):
    global _WORKER
    _WORKER = planner


def _worker_search(args):
    i, s_i, (domain, dim, factors, log_ev), budget, horizon, seed = args
    density = factors[0][1] if len(factors) == 1 else FactoredPoly(factors, dim)
    groups = [g for g, _ in factors]
    belief = PolynomialBelief(
        domain, dim, density=density, groups=groups if len(groups) > 1 else None, log_evidence=log_ev
    )
    return _search(_WORKER, i, s_i, belief, budget, horizon, seed)


class BiddingPlanner:
    """The bidding controller over a :class:`JointSAModel` (a Planner over joint actions).

    Args:
        model: the joint model (its robots give the single-robot models).
        settings: :class:`BiddingSettings`.
        seed: base seed; robot i's search at decision t is seeded from (seed, t, i).

    A decision's budget is the system's: with ``parallel=False`` each of the n unfinished robots
    gets ``1/n`` of it (equal wall time per decision to a single search); with W workers each
    gets ``min(W, n)/n`` of it.
    """

    def __init__(self, model: JointSAModel, settings: BiddingSettings | None = None, seed: int = 0):
        if not isinstance(model, JointSAModel):
            raise TypeError(f"the bidding system plans over a JointSAModel, got {type(model).__name__}")
        self.model, self.settings, self.seed = model, settings or BiddingSettings(), int(seed)
        st = self.settings
        self.bonus_models = [
            BonusModel(r, st.alpha, st.horizon, st.expected_rewards, st.rescue_value) for r in model.robots
        ]
        self._pool = None
        self.reset()

    def reset(self) -> None:
        self._decision = 0
        self._engines = {"python"}

    def advance(self, a, o) -> None:
        self._decision += 1

    def close(self) -> None:
        if self._pool is not None:
            self._pool.terminate()
            self._pool = None

    def __del__(self):
        with contextlib.suppress(Exception):  # interpreter shutdown may have torn the pool down
            self.close()

    def _seed(self, i: int) -> int:
        return (self.seed * 1_000_003 + self._decision * 101 + i) % (2**63)

    def bids(self, s: tuple, belief, budget: Budget, horizon: int) -> list[dict]:
        """Per robot: ``{"robot", "bid", "human", "auto", "q", "simulations"}`` (finished robots omitted)."""
        m, st = self.model, self.settings
        live = [i for i, (r, si) in enumerate(zip(m.robots, s)) if not r.model.is_terminal(si)]
        if not live:
            return []
        if st.parallel and len(live) > 1:
            share = min(st.workers, len(live)) / len(live)
            if self._pool is None:
                self._pool = mp.get_context("fork").Pool(st.workers, initializer=_worker_init, initargs=(self,))
            packed = (belief.domain, belief.dim, belief.factors, belief.log_evidence)
            jobs = [(i, s[i], packed, _robot_budget(budget, share), horizon, self._seed(i)) for i in live]
            results = self._pool.map(_worker_search, jobs)
        else:
            per = _robot_budget(budget, 1.0 / len(live))
            results = [_search(self, i, s[i], belief, per, horizon, self._seed(i)) for i in live]
        self._engines = {res[4] for res in results}
        out = []
        for i, (q, visits, sims, _, _) in zip(live, results):
            r = m.robots[i]
            qa = {a: (q[a] if visits[a] > 0 else _NEG) for a in r.auto_actions(s[i])}
            qh = {a: (q[a] if visits[a] > 0 else _NEG) for a in r.human_actions(s[i])}
            best_a = max(qa, key=qa.get)
            best_h = max(qh, key=qh.get) if qh else None
            bid = qh[best_h] - qa[best_a] if best_h is not None and qh[best_h] > _NEG else _NEG
            out.append({"robot": i, "bid": bid, "human": best_h, "auto": best_a, "q": q, "simulations": sims})
        return out

    def plan(self, s: tuple, belief, budget: Budget | float, steps_left: int | None = None) -> PlanResult:
        """Bid, allocate the human, and return the joint action.

        Returns:
            PlanResult over the joint actions: ``q_values`` holds the additive estimate
            ``Σ_i Q_i`` for "nobody" and for each robot given the human (the others at their best
            robot action); ``info["bids"]`` the bids, ``info["human"]`` the robot given the human.
        """
        t0 = time.perf_counter()
        budget = Budget.of(budget)
        horizon = self.settings.horizon if steps_left is None else max(1, min(self.settings.horizon, steps_left))
        m = self.model
        bids = self.bids(s, belief, budget, horizon)
        winner = None
        for b in bids:  # strict '>' keeps the lowest index on ties (seed §6.2.3)
            if b["bid"] > 0 and (winner is None or b["bid"] > winner["bid"]):
                winner = b
        choices = [0] * m.K
        for b in bids:
            choices[b["robot"]] = b["auto"]
        if winner is not None:
            choices[winner["robot"]] = winner["human"] - m.robots[winner["robot"]].num_auto
        h = None if winner is None else winner["robot"]
        action = m.encode(h, choices)
        q = np.full(m.num_actions, np.nan)
        visits = np.zeros(m.num_actions, dtype=np.int64)
        base = sum(b["q"][b["auto"]] for b in bids)
        auto = [0] * m.K
        for b in bids:
            auto[b["robot"]] = b["auto"]
        q[m.encode(None, auto)] = base
        for b in bids:
            if b["bid"] > _NEG:
                full = list(auto)
                full[b["robot"]] = b["human"] - m.robots[b["robot"]].num_auto
                q[m.encode(b["robot"], full)] = base + b["bid"]
        sims = int(sum(b["simulations"] for b in bids))
        visits[action] = sims
        return PlanResult(
            action,
            q,
            visits,
            max(sims, 1),
            time.perf_counter() - t0,
            float(np.nanmax(q)) if bids else 0.0,
            {"bids": [(b["robot"], b["bid"]) for b in bids], "human": h, "engine": "+".join(sorted(self._engines))},
        )


def make_bidding_planner(
    problem,
    seed: int,
    settings: MCTSSettings,
    alpha: float = 0.5,
    horizon: int = 2,
    expected_rewards: bool = True,
    rollout: str = "autonomy",
    parallel: bool = False,
    workers: int = 2,
    rescue_value: str = "prior",
    backend: str = "auto",
) -> BiddingPlanner:
    """Planner factory (conf/planner/bidding_*.yaml): the bidding system on ``problem.model`` (a JointSAModel).

    Args:
        problem: the Problem (its model must be a JointSAModel).
        seed: the planner's seed.
        settings: the engine settings each robot's BAMCP uses (budget defaults, exploration).
        alpha / horizon / expected_rewards / rollout / parallel / workers / rescue_value / backend:
            see :class:`BiddingSettings`.
    """
    if not isinstance(settings, MCTSSettings):  # Hydra hands dataclass arguments over as configs
        from omegaconf import OmegaConf

        settings = MCTSSettings(
            **(OmegaConf.to_container(settings) if OmegaConf.is_config(settings) else dict(settings))
        )
    if rollout not in ("autonomy", "random"):
        raise ValueError(f"rollout must be 'autonomy' or 'random', got {rollout!r}")
    st = BiddingSettings(
        alpha=alpha,
        horizon=horizon,
        search=replace(settings, seed=seed),
        expected_rewards=expected_rewards,
        rollout=rollout,
        parallel=parallel,
        workers=workers,
        rescue_value=rescue_value,
        backend=backend,
    )
    return BiddingPlanner(problem.model, st, seed=seed)
