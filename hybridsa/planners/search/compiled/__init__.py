"""The compiled back end of the MCTS engine (numba).

Modules, one concept each:

* ``tree``: the struct-of-arrays search tree (shapes documented there);
* ``poly``: θ-polynomials of lowered HP²-MDP rows (hybridsa/models/lowered.py);
* ``rng``: the kernel's explicit random stream (uniform and normal draws);
* ``hidden``: hidden dynamics beyond a row (seed Ch.6: a drifting θ, a level drawn from θ);
* ``evaluators``: compiled twins of the leaf evaluators and their lowering;
* ``kernel``: the one simulation loop of every compiled search (select, step, expand, evaluate, back up);
* ``planner``: :class:`CompiledMCTS`, the planner with the Python engine's API, and
  :func:`can_compile`;
* ``net``, ``belief``, ``guided_leaf``, ``guided``: guided search (the MLP's forward pass and features, categorical
  node beliefs, the network leaf of the loop, :class:`CompiledGuidedMCTS`);
* ``bid``: a robot's bid search (its lowered states and :class:`CompiledBidSearch`).
"""

from hybridsa.planners.search.compiled.planner import CompiledMCTS, can_compile

__all__ = ["CompiledMCTS", "can_compile"]
