"""θ-blind and clairvoyant baselines for HP²-MDPs (issue #17): what learning θ is worth.

For an HP²-MDP with static θ, two exact reference points bracket every learner:

* **clairvoyant**: the optimal policy of the known-θ MDP at the *true* θ.  No planner that must
  learn θ can do better in expectation over θ ~ prior.
* **θ-blind**: a policy that ignores what the run reveals about θ, either
  (a) the optimal policy at the prior-mean θ (what a planner that plugs in the mean does), or
  (b) the best θ-independent stationary policy, ``argmax_π E_θ~prior[V_θ^π(s0)]``.

``value of learning θ = (cost_blind - cost_clairvoyant) / cost_clairvoyant`` is then an upper
bound on what any belief (exact, particles) can gain over ignoring θ in that domain.

What is computable.  Both (i) and (a) are finite-horizon backward induction over the episode's
step limit (:func:`optimal_table`): the optimal policy of the *truncated* problem that the
episodes score (a run that times out pays every step it took), so it is time-indexed, shape
(H, S).  (b) is the "multi-model MDP" weighted-value problem (Steimle, Kaufman and Denton
2021), NP-hard in general; :func:`best_blind_stationary` finds a local optimum by coordinate
ascent on a sample average over prior draws, started from (a) and from the policy of the
prior-averaged MDP (θ redrawn every step, which *is* solvable exactly but is a different
problem).  Its cost, measured on fresh θ draws, is an upper bound on the best blind cost; so the
value of learning it gives is an upper bound too -- report it beside (a).

Shapes: ``S`` states, ``A`` actions, ``H`` steps (the problem's ``max_steps``), ``K`` θ draws.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hybridsa.models.mdp import TabularMDP
from hybridsa.models.memo import cached, per_model
from hybridsa.planners.make import budgetless
from hybridsa.planners.solvers.value_iteration import finite_horizon
from hybridsa.types import PlanResult


def optimal_table(model, theta, horizon: int) -> np.ndarray:
    """Optimal time-indexed policy of the known-θ MDP over ``horizon`` steps.

    Args:
        model: an HP²-MDP with ``mdp_at(theta)``.
        theta: shape (N,).
        horizon: H, steps in the episode.

    Returns:
        shape (H, S) int: ``table[H - 1 - k, s]`` is the action at step k (0-based) in state s
        (the row index is "steps to go minus one", as :func:`finite_horizon` returns it).
    """
    return finite_horizon(model.mdp_at(np.asarray(theta, dtype=float)), int(horizon)).policy


def evaluate_policy(mdp: TabularMDP, policy: np.ndarray, s0: int, steps: int, failure_states=()) -> dict:
    """Exact expected return of a policy over ``steps`` steps from ``s0`` (no sampling).

    Args:
        mdp: a TabularMDP (terminal states absorb, earning nothing).
        policy: shape (S,) stationary, or (H, S) time-indexed with H >= steps (row H-1-k at step k).
        failure_states: terminal states that end a run as a failure (e.g. SeaGrid shoals).

    Returns:
        ``{"return": E[sum of rewards], "p_timeout": P(no terminal reached), "p_fail": P(a
        failure state reached) + p_timeout}`` -- the episode runner's return and failure rate.
    """
    S = mdp.num_states
    idx = np.arange(S)
    pol = np.asarray(policy, dtype=int)
    if pol.ndim == 2 and pol.shape[0] < steps:
        raise ValueError(f"a time-indexed policy needs >= {steps} rows, got {pol.shape[0]}")
    R_all = np.where(mdp.terminal[:, None], 0.0, mdp.R)
    fail_idx = np.asarray(sorted(failure_states), dtype=int)
    dist, ret, p_ground = np.zeros(S), 0.0, 0.0
    dist[s0] = 1.0
    for k in range(steps):
        a = pol if pol.ndim == 1 else pol[pol.shape[0] - 1 - k]
        ret += dist @ R_all[idx, a]
        dist = dist @ mdp.T[idx, a]
        p_ground += float(dist[fail_idx].sum())  # mass newly absorbed in a failure state
        dist[mdp.terminal] = 0.0  # absorbed: no more reward, and not "unfinished"
    p_timeout = float(dist.sum())
    return {"return": float(ret), "p_timeout": p_timeout, "p_fail": p_timeout + p_ground}


def prior_mean_theta(problem) -> np.ndarray:
    """The prior mean of θ (shape (N,)) from the problem's exact prior."""
    return np.asarray(problem.prior.mean(), dtype=float)


# --------------------------------------------------------------------------- best blind policy
@dataclass
class BlindSearchResult:
    """Attributes:
    policy: shape (S,) the best stationary θ-independent policy found.
    objective: its mean return over the training draws.
    history: objective after each accepted round.
    """

    policy: np.ndarray
    objective: float
    history: list


def _stack(model, thetas: np.ndarray):
    mdps = [model.mdp_at(t) for t in thetas]
    T = np.stack([m.T for m in mdps])  # (K, S, A, S)
    R = np.stack([np.where(m.terminal[:, None], 0.0, m.R) for m in mdps])  # (K, S, A)
    return T, R, mdps[0].legal, mdps[0].terminal


def _values(T, R, pol, s0, steps):
    """Per-draw time-indexed values of a stationary policy and occupancies.

    Returns:
        J (K,) returns from s0; V (steps+1, K, S) with V[t] = value with t steps to go;
        D (steps, K, S) occupancy at step k (before acting).
    """
    K, S = T.shape[:2]
    idx = np.arange(S)
    Tp, Rp = T[:, idx, pol], R[:, idx, pol]  # (K, S, S), (K, S)
    V = np.zeros((steps + 1, K, S))
    for t in range(1, steps + 1):
        V[t] = Rp + np.einsum("kij,kj->ki", Tp, V[t - 1])
    D = np.zeros((steps, K, S))
    d = np.zeros((K, S))
    d[:, s0] = 1.0
    for k in range(steps):
        D[k] = d
        d = np.einsum("ki,kij->kj", d, Tp)
    return V[steps][:, s0], V, D


def best_blind_stationary(
    model, thetas: np.ndarray, s0: int, steps: int, inits, terminal=None, max_rounds: int = 30
) -> BlindSearchResult:
    """Local search for ``argmax_π mean_k V_{θ_k}^π(s0)`` over stationary deterministic π.

    Each round scores every single-state switch ``π(s) -> a`` by its first-order gain
    ``Σ_k Σ_t d_{k,t}(s) (Q_{k,t}(s, a) - V_{k,t}(s))`` (the performance-difference lemma with the
    current occupancies), then tries switching all positive states at once, and, if that does
    not improve the exact objective, the best single switches one by one.  Stops when no tried
    switch improves (a local optimum).

    Args:
        thetas: shape (K, N) training draws from the prior.
        inits: starting policies, each shape (S,); the best final one is returned.

    Returns:
        :class:`BlindSearchResult`.
    """
    T, R, legal, term = _stack(model, np.asarray(thetas, dtype=float))
    best = None
    for init in inits:
        pol = np.where(legal[np.arange(len(init)), init], init, legal.argmax(axis=1)).astype(int)
        J, V, D = _values(T, R, pol, s0, steps)
        obj, hist = float(J.mean()), [float(J.mean())]
        for _ in range(max_rounds):
            # gain[s, a] = Σ_k Σ_k' D[k', k, s] (R[k,s,a] + T[k,s,a,:]·V[steps-k'-1, k] - V[steps-k', k, s])
            gain = np.zeros(legal.shape)
            for step in range(steps):
                togo = steps - step
                Q = R + np.einsum("ksaj,kj->ksa", T, V[togo - 1])  # (K, S, A)
                gain += np.einsum("ks,ksa->sa", D[step], Q - V[togo][:, :, None])
            gain = np.where(legal & ~term[:, None], gain, -np.inf)
            gain[np.arange(len(pol)), pol] = -np.inf
            cand = np.argwhere(gain > 1e-9 * max(1.0, abs(obj)))
            if not len(cand):
                break
            order = cand[np.argsort(-gain[cand[:, 0], cand[:, 1]])]
            improved = False
            tries = [order] + [order[i : i + 1] for i in range(min(len(order), 8))]
            for sw in tries:
                new = pol.copy()
                seen = set()
                for s, a in sw:
                    if s not in seen:
                        new[s], _ = a, seen.add(s)
                Jn, Vn, Dn = _values(T, R, new, s0, steps)
                if Jn.mean() > obj + 1e-9:
                    pol, obj, V, D, improved = new, float(Jn.mean()), Vn, Dn, True
                    break
            hist.append(obj)
            if not improved:
                break
        if best is None or obj > best.objective:
            best = BlindSearchResult(pol, obj, hist)
    return best


def theta_grid(domain: str, dim: int, points: int = 3) -> np.ndarray:
    """A small grid of θ' for plug-in policies: box ``points^N`` (in (0, 1)), simplex: the
    vertices, edge midpoints and the centroid.  Shape (G, N)."""
    if domain == "box":
        axis = (np.arange(points) + 0.5) / points
        return np.stack(np.meshgrid(*[axis] * dim, indexing="ij"), axis=-1).reshape(-1, dim)
    eye = np.eye(dim)
    mids = [(eye[i] + eye[j]) / 2 for i in range(dim) for j in range(i + 1, dim)]
    return np.vstack([eye, *mids, np.full(dim, 1.0 / dim)])


def best_blind(problem, train_thetas: np.ndarray, grid_points: int | None = None, top: int = 3) -> dict:
    """The best θ-blind policies found from ``train_thetas`` (K, N) prior draws.

    Candidates: the plug-in policies ``π_θ'`` (optimal at a fixed θ', time-indexed) for θ' on
    :func:`theta_grid` (``grid_points`` per axis; default 3 up to N = 3 and 2 beyond, so at
    most 64 candidates) and the prior mean; then :func:`best_blind_stationary` started from the
    ``top`` best plug-ins' first-step rows and from the prior-averaged MDP's policy.

    Returns:
        ``{"plugin": (H, S) best plug-in table, "plugin_theta": (N,), "stationary": (S,)}``
        (each the best on the training draws; evaluate them on fresh draws).
    """
    model, s0, H = problem.model, problem.initial_state, problem.max_steps
    if grid_points is None:
        grid_points = 3 if model.dim <= 3 else 2
    mdps = [model.mdp_at(t) for t in train_thetas]
    cands = np.vstack([prior_mean_theta(problem)[None, :], theta_grid(model.domain, model.dim, grid_points)])
    scored = []
    for th in cands:
        tab = optimal_table(model, th, H)
        scored.append((np.mean([evaluate_policy(m, tab, s0, H)["return"] for m in mdps]), tuple(th), tab))
    scored.sort(key=lambda r: -r[0])
    inits = [tab[-1] for _, _, tab in scored[:top]] + [averaged_mdp_policy(model, train_thetas, H)]
    stat = best_blind_stationary(model, train_thetas, s0, H, inits)
    return {"plugin": scored[0][2], "plugin_theta": np.array(scored[0][1]), "stationary": stat.policy}


def averaged_mdp_policy(model, thetas: np.ndarray, steps: int) -> np.ndarray:
    """First-step action table of the prior-averaged MDP (mean of T over draws): shape (S,)."""
    mdps = [model.mdp_at(t) for t in thetas]
    T = np.mean([m.T for m in mdps], axis=0)
    R = np.mean([m.R for m in mdps], axis=0)
    avg = TabularMDP(T, R, mdps[0].discount, terminal=mdps[0].terminal, legal=mdps[0].legal)
    return finite_horizon(avg, steps).policy[-1]


def value_of_learning(problem, worlds: int, train: int, rng: np.random.Generator, stationary: bool = True) -> dict:
    """Exact costs of the baselines over ``worlds`` prior draws (``problem.sample_hidden``).

    Policies: ``clairvoyant`` (optimal at each true θ), ``prior_mean``, and with ``train > 0`` the
    :func:`best_blind` ``blind_plugin`` / ``blind_stationary`` found on ``train`` other draws;
    ``north`` (action 0 everywhere) on SeaGrid problems.  Each is evaluated exactly at every
    true θ over ``problem.max_steps`` steps (:func:`evaluate_policy`); a failure is a timeout or
    a state in ``problem.info["failure_states"]``.

    Returns:
        ``{"policies": {name: {"cost", "se", "fail"}}, "value_of_learning": {name: {"ratio",
        "se"}}, "worlds": int}``; costs are positive (= -return).
    """
    thetas = np.array([problem.sample_hidden(rng) for _ in range(worlds)], dtype=float)
    train_thetas = np.array([problem.sample_hidden(rng) for _ in range(train)], dtype=float)
    model, s0, H = problem.model, problem.initial_state, problem.max_steps
    fails = tuple(problem.info.get("failure_states", ()))
    pols = {"prior_mean": optimal_table(model, prior_mean_theta(problem), H)}
    plugin_theta = None
    if stationary and train:
        found = best_blind(problem, train_thetas)
        pols["blind_plugin"], pols["blind_stationary"] = found["plugin"], found["stationary"]
        plugin_theta = found["plugin_theta"].tolist()
    if problem.name.startswith("seagrid"):
        pols["north"] = np.zeros(model.num_states, dtype=int)  # SeaGrid action 0 is north
    cost = {k: [] for k in ["clairvoyant", *pols]}
    fail = {k: [] for k in cost}
    for th in thetas:
        mdp = model.mdp_at(th)
        for name, pol in [("clairvoyant", optimal_table(model, th, H)), *pols.items()]:
            r = evaluate_policy(mdp, pol, s0, H, fails)
            cost[name].append(-r["return"])
            fail[name].append(r["p_fail"])
    c = {k: np.array(v) for k, v in cost.items()}
    out = {
        "policies": {
            k: {"cost": float(v.mean()), "se": float(v.std(ddof=1) / np.sqrt(len(v))), "fail": float(np.mean(fail[k]))}
            for k, v in c.items()
        },
        "value_of_learning": {},
        "worlds": worlds,
        "train": train,
        "plugin_theta": plugin_theta,
    }
    blind = [k for k in pols if k != "north"]
    best = min(blind, key=lambda k: c[k].mean())
    out["best_blind"] = best  # chosen on the test worlds among <= 3: biased low, so the VoL is conservative
    base = c["clairvoyant"].mean()
    for k in pols:
        d = c[k] - c["clairvoyant"]
        out["value_of_learning"][k] = {
            "ratio": float(d.mean() / base),
            "se": float(d.std(ddof=1) / np.sqrt(len(d)) / base),
        }
    return out


def best_blind_draws(problem, num_draws: int = 64, seed: int = 0) -> tuple[np.ndarray, dict]:
    """``(thetas (K, N), best_blind(problem, thetas))`` on ``num_draws`` seeded prior draws, memoised per
    model: the θ-blind baseline and the blind-policy value leaf (``value_leaf.py``) share one search,
    which takes minutes on the SeaGrid strait."""

    def solve():
        rng = np.random.default_rng(seed)
        thetas = np.array([problem.sample_hidden(rng) for _ in range(int(num_draws))], dtype=float)
        return thetas, best_blind(problem, thetas)

    return per_model(problem.model, ("best_blind", int(num_draws), int(seed), int(problem.max_steps)), solve)


def blind_policy_values(problem, num_draws: int = 64, seed: int = 0) -> np.ndarray:
    """Values ``V (S,)`` of the best θ-blind stationary policy (:func:`best_blind_draws`) over the
    problem's step limit from every state, averaged over the same seeded prior draws."""
    thetas, found = best_blind_draws(problem, num_draws, seed)
    T, R, _, _ = _stack(problem.model, thetas)
    H = int(problem.max_steps)
    _, V, _ = _values(T, R, found["stationary"], problem.initial_state, H)  # V (H+1, K, S)
    return V[H].mean(axis=0)


# --------------------------------------------------------------------------- planners
class _TablePlanner:
    """A planner that reads its action from an (H, S) or (S,) table (no search, no belief)."""

    def __init__(self, problem, num_actions: int):
        self.problem, self.num_actions = problem, num_actions
        self.horizon = int(problem.max_steps)
        self.table: np.ndarray | None = None
        self._t = 0

    def reset(self) -> None:
        self._t = 0

    def advance(self, a, o) -> None:
        self._t += 1

    def plan(self, s, belief=None, budget=None, steps_left=None) -> PlanResult:
        if self.table is None:
            raise RuntimeError(f"{type(self).__name__} has no policy yet (ClairvoyantPlanner needs observe_truth)")
        tab = self.table
        if tab.ndim == 2:  # time-indexed: row H-1-k at step k; past the limit keep the last row
            a = int(tab[max(tab.shape[0] - 1 - self._t, 0), s])
        else:
            a = int(tab[s])
        visits = np.zeros(self.num_actions)
        visits[a] = 1.0
        return PlanResult(a, np.full(self.num_actions, np.nan), visits, 0, 0.0)


class ThetaBlindPlanner(_TablePlanner):
    """The θ-blind baseline: ignores every observation.

    Args:
        problem: the episode's Problem (an HP²-MDP model with ``mdp_at``).
        mode: ``'prior_mean'`` -- the optimal (time-indexed) policy at the prior-mean θ;
            ``'plugin'`` -- the best plug-in policy ``π_θ'`` over a θ' grid; or ``'stationary'`` --
            the best stationary policy found (:func:`best_blind`), both on ``num_draws`` prior draws.
        num_draws, seed: the stationary search's sample of θ (seeded).
    """

    def __init__(self, problem, mode: str = "prior_mean", num_draws: int = 64, seed: int = 0):
        super().__init__(problem, problem.model.num_actions)
        if mode not in ("prior_mean", "plugin", "stationary"):
            raise ValueError(f"ThetaBlindPlanner mode must be 'prior_mean', 'plugin' or 'stationary', got {mode!r}")
        self.mode, self.num_draws, self.seed = mode, int(num_draws), int(seed)
        # The runner may build a planner per episode: solve once per (model, settings).
        self._key = ("theta_blind", mode, self.num_draws, self.seed, self.horizon)
        self.table = cached(problem.model, self._key)  # solved by an earlier planner of this model, or None

    def _solve(self) -> np.ndarray:
        # At the first plan, not at construction: the stationary search takes minutes on the SeaGrid
        # strait, and configs are built (e.g. checked) far more often than they are run.
        problem = self.problem

        def solve() -> np.ndarray:
            if self.mode == "prior_mean":
                return optimal_table(problem.model, prior_mean_theta(problem), self.horizon)
            return best_blind_draws(problem, self.num_draws, self.seed)[1][self.mode]

        return per_model(problem.model, self._key, solve)

    def plan(self, s, belief=None, budget=None, steps_left=None) -> PlanResult:
        if self.table is None:
            self.table = self._solve()
        return super().plan(s, belief, budget, steps_left)


class ClairvoyantPlanner(_TablePlanner):
    """The clairvoyant baseline: the optimal policy at the true θ, told by the episode runner.

    ``run_episode`` calls :meth:`observe_truth` with the true hidden part right after sampling it
    and after every world step (θ is static, so the table is solved once per distinct θ).
    """

    def __init__(self, problem, cache_size: int = 8):
        super().__init__(problem, problem.model.num_actions)
        self._cache: dict[tuple, np.ndarray] = {}
        self.cache_size = int(cache_size)

    def observe_truth(self, x) -> None:
        key = tuple(float(v) for v in np.atleast_1d(np.asarray(x, dtype=float)))
        if key not in self._cache:
            if len(self._cache) >= self.cache_size:
                self._cache.pop(next(iter(self._cache)))
            self._cache[key] = optimal_table(self.problem.model, np.array(key), self.horizon)
        self.table = self._cache[key]


class CertaintyEquivalentPlanner(_TablePlanner):
    """A simple learner between the two baselines: plug in the *posterior* mean θ each step.

    At every decision it solves the known-θ problem at ``belief.mean()`` for the steps left and
    acts greedily (no exploration bonus: it learns only from what its route reveals).  Its cost,
    against the clairvoyant and θ-blind ones, shows how much of the value of learning θ a
    domain lets a learner take.  Solves are cached by the mean rounded to ``decimals``.
    """

    def __init__(self, problem, decimals: int = 3, cache_size: int = 256):
        super().__init__(problem, problem.model.num_actions)
        self.decimals, self.cache_size = int(decimals), int(cache_size)
        self._cache: dict[tuple, np.ndarray] = {}

    def plan(self, s, belief=None, budget=None, steps_left=None) -> PlanResult:
        key = tuple(np.round(np.asarray(belief.mean(), dtype=float), self.decimals))
        if key not in self._cache:
            if len(self._cache) >= self.cache_size:
                self._cache.pop(next(iter(self._cache)))
            self._cache[key] = optimal_table(self.problem.model, np.array(key), self.horizon)
        self.table = self._cache[key]
        return super().plan(s, belief, budget, steps_left)


@budgetless
def certainty_equivalent_planner(problem, seed: int = 0, settings=None):
    """Planner factory (budgetless: no search): :class:`CertaintyEquivalentPlanner`."""
    return CertaintyEquivalentPlanner(problem)


@budgetless
def theta_blind_planner(problem, seed: int = 0, settings=None, mode: str = "prior_mean", num_draws: int = 64):
    """Planner factory (budgetless: no search): :class:`ThetaBlindPlanner` (the search draws use
    a fixed seed 0 by default so every episode meets the same blind policy)."""
    return ThetaBlindPlanner(problem, mode=mode, num_draws=num_draws)


@budgetless
def clairvoyant_planner(problem, seed: int = 0, settings=None):
    """Planner factory (budgetless: no search): :class:`ClairvoyantPlanner`."""
    return ClairvoyantPlanner(problem)
