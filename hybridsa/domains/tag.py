"""Tag (Pineau, Gordon & Thrun 2003) as a generative MOMDP: the robot's cell is observed.

Source: J. Pineau, G. Gordon and S. Thrun, "Point-based value iteration: An anytime algorithm
for POMDPs", IJCAI 2003, §5.2 (the Tag domain).  A robot must tag an opponent on a 29-cell map:
a 10 x 2 corridor with a 3 x 3 room above columns 5-7 (``MAP`` below, row 0 at the bottom).

* **State.** Observable ``s``: the robot's cell (0..28).  Hidden ``x``: the opponent's cell.
* **Actions:** 0 north, 1 east, 2 south, 3 west, 4 tag.  The robot moves deterministically; a
  move into a wall leaves it in place; ``tag`` does not move it.
* **Opponent.** It moves away from the robot with probability 0.8 and stays with probability
  0.2, from both players' positions before the move.  The 0.8 is split evenly between the
  north/south and east/west axes; within an axis it is split evenly over the directions that
  do not decrease the coordinate distance to the robot (both directions when the coordinates are
  equal).  A move into a wall stays, so walls raise the probability of staying.  This is the
  original rule as reproduced by TagPOMDPProblem.jl's ``orig_transition`` (it additionally
  filters moves by graph distance, which this implementation does not).
* **Rewards:** -1 per move, +10 for a tag in the opponent's cell (the episode ends), -10 for a
  tag elsewhere (the opponent still moves).  Discount 0.95.
* **Observations** ``o = s' * 2 + seen``, ``seen = 1`` when robot and opponent share a cell after
  the step (Pineau et al.: the opponent is visible only then).

The classic file has 870 states (29 robot cells x (29 opponent cells + "tagged")).  The flat form
here (:meth:`Tag.to_sparse_pomdp`) has 29 x 29 + 1 = 842: the 29 "tagged" states are absorbing
and reward-free, so one absorbing state stands for all of them.
"""

from __future__ import annotations

import numpy as np

from hybridsa.beliefs.categorical import CategoricalBelief
from hybridsa.models.outcome_model import OutcomeModel
from hybridsa.types import Problem

NORTH, EAST, SOUTH, WEST, TAG = 0, 1, 2, 3, 4
MOVES = ((0, 1), (1, 0), (0, -1), (-1, 0))  # (dcol, drow) of N, E, S, W
MAP = (
    "xxxxxoooxx",  # row 4 (top)
    "xxxxxoooxx",
    "xxxxxoooxx",
    "oooooooooo",
    "oooooooooo",
)  # row 0 (bottom)


def tag_cells(grid=MAP) -> list[tuple[int, int]]:
    """Open cells ``(col, row)`` with row 0 at the bottom, in index order (row-major from the bottom)."""
    rows = len(grid)
    return [(c, r) for r in range(rows) for c in range(len(grid[0])) if grid[rows - 1 - r][c] == "o"]


class Tag(OutcomeModel):
    """Tag as a generative MOMDP (see the module docstring).

    Args:
        move_away: probability that the opponent tries to move away (0.8).
        discount: gamma (0.95).
        step_reward / tag_reward / tag_penalty: -1, +10, -10.
        grid: the map rows, top first ('o' open, 'x' wall).
    """

    num_signals = 2

    def __init__(
        self,
        move_away: float = 0.8,
        discount: float = 0.95,
        step_reward: float = -1.0,
        tag_reward: float = 10.0,
        tag_penalty: float = -10.0,
        grid=MAP,
    ):
        if not 0.0 <= move_away <= 1.0:
            raise ValueError(f"move_away must lie in [0, 1], got {move_away}")
        self.cells = tag_cells(grid)
        self.index = {c: i for i, c in enumerate(self.cells)}
        N = len(self.cells)
        self.num_states = self.num_hidden = N
        self.num_actions = 5
        self.discount, self.move_away = float(discount), float(move_away)
        self.step_reward, self.tag_reward, self.tag_penalty = step_reward, tag_reward, tag_penalty
        # neighbour[i][d]: the cell reached from i in direction d (i itself at a wall)
        self.neighbour = [
            [self.index.get((c + dc, r + dr), i) for dc, dr in MOVES] for i, (c, r) in enumerate(self.cells)
        ]
        self._opp = {}  # (robot, opponent) -> [(p, opponent')]
        self._actions = tuple(range(5))
        self.terminal = np.zeros(N, dtype=bool)
        self.names = {"actions": ["north", "east", "south", "west", "tag"]}
        self._init_cache()

    def actions(self, s: int) -> tuple[int, ...]:
        return self._actions

    def opponent_moves(self, robot: int, opp: int) -> list[tuple[float, int]]:
        """``[(p, opponent')]``: the opponent's move distribution given both cells (before the step)."""
        key = (robot, opp)
        out = self._opp.get(key)
        if out is None:
            (rc, rr), (oc, orow) = self.cells[robot], self.cells[opp]
            ns = [d for d, ok in ((NORTH, rr <= orow), (SOUTH, rr >= orow)) if ok]
            ew = [d for d, ok in ((EAST, rc <= oc), (WEST, rc >= oc)) if ok]
            dist: dict = {opp: 1.0 - self.move_away}
            for dirs in (ns, ew):
                for d in dirs:
                    nxt = self.neighbour[opp][d]
                    dist[nxt] = dist.get(nxt, 0.0) + self.move_away / 2 / len(dirs)
            out = self._opp[key] = [(p, c) for c, p in sorted(dist.items()) if p > 0]
        return out

    def outcomes(self, s: int, x: int, a: int) -> list[tuple[float, tuple]]:
        """Exact one-step distribution ``[(p, (s', x', r, done, o))]``."""
        if a == TAG and s == x:
            return [(1.0, (s, x, self.tag_reward, True, s * 2 + 1))]
        s2 = s if a == TAG else self.neighbour[s][a]
        r = self.tag_penalty if a == TAG else self.step_reward
        return [(p, (s2, x2, r, False, s2 * 2 + (x2 == s2))) for p, x2 in self.opponent_moves(s, x)]

    def is_terminal(self, s: int) -> bool:
        return False


def make_tag_problem(
    robot_start: int = 0, move_away: float = 0.8, discount: float = 0.95, max_steps: int = 100
) -> Problem:
    """Tag as an episode: the opponent starts uniformly over the 29 cells.

    Pineau et al. draw the robot's start uniformly too; a Problem has one start state, so it is
    ``robot_start`` (cell 0, the bottom-left corner, by default).
    """
    model = Tag(move_away, discount)
    if not 0 <= robot_start < model.num_states:
        raise ValueError(f"robot_start must be a cell in 0..{model.num_states - 1}, got {robot_start}")
    prior = CategoricalBelief.uniform(model.num_hidden, model)
    return Problem(
        name="tag",
        model=model,
        prior=prior,
        initial_state=robot_start,
        sample_hidden=lambda rng: int(rng.integers(model.num_hidden)),
        max_steps=max_steps,
        timeout_is_failure=False,
        # the parameters, so a net trained on one Tag is refused for another (learn/guided.py)
        info={"robot_start": int(robot_start), "move_away": float(move_away), "discount": float(discount)},
    )
