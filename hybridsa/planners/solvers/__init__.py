"""Exact and model-based solvers: the Bayes-optimal finite-horizon solver, value iteration, QMDP, a robot's
autonomy-only values."""
