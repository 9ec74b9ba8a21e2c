"""The search: one MCTS loop with two engines (the Python reference, mcts.py, and the compiled one, compiled/),
its tree, selection rules, plug-in contract (plugins.py), leaf evaluators and the searches built on it (bidding)."""
