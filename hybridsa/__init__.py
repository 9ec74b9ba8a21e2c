"""hybridsa: planning in shared-autonomy systems with stochastic, partially observable operators.

The small public API.  The one obvious path: ``read_pomdp`` (a ``.pomdp`` file) or a domain's Problem,
``make_planner`` (the compiled engine where the model lowers, else the Python one), ``run_episode``.  Beside them:
the contracts, both engines (``MCTS``; ``CompiledMCTS``, imported on first use since it loads numba) and their
plug-ins, the beliefs, the model builders, and the exact and value-iteration solvers.  The learned layer
(``hybridsa.learn``, which imports torch) and the domains are imported from their modules.
"""

from hybridsa.beliefs import (
    BAMOMDPBelief,
    BernsteinPoly,
    CategoricalBelief,
    DirichletCounts,
    FactoredPoly,
    ParticleFilter,
    PolynomialBelief,
    WeightedParticles,
)
from hybridsa.io.cassandra import read_pomdp
from hybridsa.models.hppmdp import HPPMDP
from hybridsa.models.mdp import TabularMDP
from hybridsa.models.pomdp import TabularPOMDP
from hybridsa.planners.make import make_planner
from hybridsa.planners.search.evaluators import PolicyRollout, RandomRollout, UniformPrior, ValueFunction, ValueTable
from hybridsa.planners.search.mcts import MCTS, MCTSSettings
from hybridsa.planners.search.plugins import ActionPrior, LeafEvaluator
from hybridsa.planners.solvers.exact import ExactPlanner, ExactSolver, ExactTooLarge
from hybridsa.planners.solvers.value_iteration import finite_horizon, value_iteration
from hybridsa.runs.episodes import EpisodeResult, run_episode
from hybridsa.types import (
    Belief,
    Budget,
    ImpossibleObservation,
    Model,
    ModelError,
    Planner,
    PlanResult,
    Problem,
    StepResult,
    make_rngs,
    truncate_problem,
)

__version__ = "0.1.0"


def __getattr__(name: str):
    """``hybridsa.CompiledMCTS``, imported on first use (it loads numba, which ``import hybridsa`` does not need)."""
    if name == "CompiledMCTS":
        from hybridsa.planners.search.compiled import CompiledMCTS

        return CompiledMCTS
    raise AttributeError(f"module 'hybridsa' has no attribute {name!r}")


__all__ = [
    "HPPMDP",
    "MCTS",
    "ActionPrior",
    "BAMOMDPBelief",
    "Belief",
    "BernsteinPoly",
    "Budget",
    "CategoricalBelief",
    "CompiledMCTS",
    "DirichletCounts",
    "EpisodeResult",
    "ExactPlanner",
    "ExactSolver",
    "ExactTooLarge",
    "FactoredPoly",
    "ImpossibleObservation",
    "LeafEvaluator",
    "MCTSSettings",
    "Model",
    "ModelError",
    "ParticleFilter",
    "PlanResult",
    "Planner",
    "PolicyRollout",
    "PolynomialBelief",
    "Problem",
    "RandomRollout",
    "StepResult",
    "TabularMDP",
    "TabularPOMDP",
    "UniformPrior",
    "ValueFunction",
    "ValueTable",
    "WeightedParticles",
    "finite_horizon",
    "make_planner",
    "make_rngs",
    "read_pomdp",
    "run_episode",
    "truncate_problem",
    "value_iteration",
]
