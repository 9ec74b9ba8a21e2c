"""The plug-in contract of both search engines, in one place: leaf evaluators and action priors.

The Python engine (hybridsa/planners/search/mcts.py) and the compiled one (hybridsa/planners/search/compiled/planner.py) are
configured by four plug-ins: a **root sampler** (any belief's ``sample``; its compiled twin is the mixture table
its ``lower_root`` declares, drawn inside the kernel, or ``sample_arrays``: the Belief contract in hybridsa/types.py), a **leaf evaluator** and an **action prior**
(PUCT), and a domain's **knowledge** (Silver & Veness's legal and preferred actions, UCB1 only).  The evaluator and
the prior subclass :class:`LeafEvaluator` and :class:`ActionPrior` below, whose methods are every hook
the engines call, each documented here once, with a default that does nothing.  The engines call the hooks
directly: a plug-in overrides what it needs.  Knowledge subclasses
:class:`hybridsa.models.knowledge.ActionKnowledge` (a domain provides it: the domains layer may not import this
one); its hooks are in the second table.

When each hook runs:

==================  =====================  ===========================================================
hook                who calls it           when
==================  =====================  ===========================================================
``bind``            both engines           once, at the planner's construction
``prepare``         both engines           at ``reset`` (before an episode): load what the first search
                                           would otherwise load (a checkpoint), so its time is search
``start_search``    both engines           at each ``plan``, before the root is made: the root, the
                                           search depth and the episode's ``steps_left`` (or None)
``evaluate``        the Python engine      at each new leaf
``probabilities``   the Python engine      at each new node (PUCT)
``search_info``     the Python engine      after each ``plan``; merged into ``PlanResult.info``
``lower``           the compiled engine    once, at construction: the compiled twin, or None (then
                                           ``backend=auto`` runs the Python engine)
``lower_search``    the compiled engine    at each ``plan``, after ``start_search``: a twin for this
                                           search only (a per-search table), or None to keep ``lower``'s
==================  =====================  ===========================================================

The knowledge's hooks (hybridsa/models/knowledge.py); the planner owns the real history's counters, the knowledge
object holds no episode state (one object may serve several planners):

==================  =====================  ===========================================================
hook                who calls it           when
==================  =====================  ===========================================================
``initial``         both engines           at construction and ``reset``: the empty history's counters
``step``            both engines           at ``advance`` (the real step; also when the tree is
                                           dropped), and the Python engine at each simulated step
``levels``          both engines           at a new root (the compiled engine) and at each new node
                                           (the Python engine): illegal / legal / preferred
``rollout_actions`` the Python engine      at each step of a random rollout
``lower``           the compiled engine    at each kernel call: the tables, the rule and the root's
                                           counters (the rule's ``action_levels`` runs in the kernel)
==================  =====================  ===========================================================

The compiled twin is what the plug-in declares through ``lower``, not a lookup by its type, so a subclass that
changes ``evaluate`` must also say what it lowers to (the built-in evaluators refuse to lower a subclass that
overrides ``evaluate`` without overriding ``lower``: :meth:`LeafEvaluator.evaluates_as`).
"""

from __future__ import annotations

from collections.abc import Hashable, Sequence
from typing import Any

import numpy as np

from hybridsa.models.knowledge import ActionKnowledge
from hybridsa.types import FastRNG


class LeafEvaluator:
    """A leaf evaluator: the return estimated from a newly expanded node (the module docstring lists the hooks).

    Attributes:
        needs_belief: ``evaluate`` receives the node's belief as a fifth argument (the Python engine then tracks
            node beliefs; such an evaluator lowers only through its own ``lower``).
    """

    needs_belief = False

    def bind(self, model, discount: float, np_rng: np.random.Generator) -> None:
        """Once, at construction: the planning model, its discount and the planner's numpy stream."""
        self.model, self.discount, self.np_rng = model, discount, np_rng

    def evaluate(self, s: Hashable, x: Any, depth_left: int, rng: FastRNG, belief=None) -> float:
        """The estimated return from ``(s, x)`` with ``depth_left`` steps left (0 when none are)."""
        raise NotImplementedError

    def prepare(self, lowered, max_depth: int) -> None:
        """At ``reset``: ``lowered`` is the compiled engine's LoweredModel, None on the Python engine."""

    def start_search(self, s: Hashable, belief, depth: int, steps_left: int | None = None) -> None:
        """At each ``plan``: the root's state and belief, the search depth ``depth`` (steps per simulation,
        ``min(max_depth, steps_left)``) and ``steps_left``, the decisions left in the episode (None: not known, a
        continuing problem).  A node ``d`` steps below the root has ``depth - d`` steps of search left (what
        ``evaluate`` gets as ``depth_left``) and ``steps_left - d`` steps left in the episode: a leaf estimating
        the return to the episode's end (a finite-horizon net) is asked with the latter."""

    def search_info(self) -> dict:
        """After each Python-engine ``plan``: entries for ``PlanResult.info``."""
        return {}

    def lower(self, lowered):
        """The compiled twin for the planner's life, a ``LoweredEvaluator`` (hybridsa/planners/search/compiled/
        evaluators.py) for ``lowered`` (this evaluator is bound), or None: it does not compile."""
        return

    def lower_search(self, lowered):
        """The compiled twin for the coming search only (after :meth:`start_search`), or None to keep ``lower``'s."""
        return

    def evaluates_as(self, cls: type) -> bool:
        """Whether ``evaluate`` is ``cls``'s own: a built-in evaluator's ``lower`` describes ``cls.evaluate``, so a
        subclass that replaces ``evaluate`` (and not ``lower``) must not inherit that twin."""
        return type(self).evaluate is cls.evaluate


class ActionPrior:
    """A PUCT prior over the legal actions of a new node (the module docstring lists the hooks).

    Attributes:
        needs_belief: ``probabilities`` receives the node's belief (else None).
    """

    needs_belief = False

    def probabilities(self, s: Hashable, actions: Sequence[int], belief, depth: int) -> list[float]:
        """Prior mass on each of ``actions`` (legal, in the model's order) at a node ``depth`` steps below the root."""
        raise NotImplementedError

    def start_search(self, s: Hashable, belief, depth: int, steps_left: int | None = None) -> None:
        """At each ``plan``, before the root is made (the prior is asked about it); the arguments are
        :meth:`LeafEvaluator.start_search`'s."""

    def search_info(self) -> dict:
        """After each Python-engine ``plan``: entries for ``PlanResult.info``."""
        return {}

    def lower(self) -> str | None:
        """``"uniform"`` when the compiled kernel's uniform PUCT prior is this prior, else None (it does not
        compile; a per-search prior table comes with the leaf evaluator's ``lower_search`` instead)."""
        return None


def check_knowledge(knowledge, settings) -> None:
    """Refuse knowledge that is not an :class:`~hybridsa.models.knowledge.ActionKnowledge`, or that meets a selection
    other than UCB1 (POMCP's prior counts and values are UCB's; PUCT has its own prior).

    Raises:
        TypeError: not an ActionKnowledge.
        ValueError: ``settings.selection`` is not "ucb1".
    """
    if knowledge is None:
        return
    if not isinstance(knowledge, ActionKnowledge):
        raise TypeError(f"knowledge {type(knowledge).__name__} must subclass hybridsa.models.knowledge.ActionKnowledge")
    if settings.selection != "ucb1":
        raise ValueError(f"knowledge levels need selection ucb1 (POMCP's UCB), got {settings.selection!r}")


def check_plugins(evaluator, prior=None) -> None:
    """Refuse plug-ins that do not subclass the contract's classes, naming the class to subclass.

    Why: the engines call every hook directly (no ``getattr`` discovery), so an object missing one would fail in
    the middle of a search; subclassing gives it the defaults.

    Raises:
        TypeError: ``evaluator`` is not a LeafEvaluator, or ``prior`` (when not None) not an ActionPrior.
    """
    if not isinstance(evaluator, LeafEvaluator):
        raise TypeError(
            f"leaf evaluator {type(evaluator).__name__} must subclass "
            "hybridsa.planners.search.plugins.LeafEvaluator (its hooks and their defaults are documented there)"
        )
    if prior is not None and not isinstance(prior, ActionPrior):
        raise TypeError(
            f"prior {type(prior).__name__} must subclass hybridsa.planners.search.plugins.ActionPrior "
            "(its hooks and their defaults are documented there)"
        )
