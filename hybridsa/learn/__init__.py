"""The learned layer: belief features, value/policy nets, targets, training, guided search."""

from hybridsa.learn.checkpoint import CheckpointError, load_checkpoint, save_checkpoint
from hybridsa.learn.features import FeatureEncoder, FeatureSpec, belief_features
from hybridsa.learn.guide import Guide, load_guide
from hybridsa.learn.guided import NetGreedyPolicy, NetPrior, NetValue, guided_mcts
from hybridsa.learn.nets import BeliefNet, NetConfig, NumpyNet

__all__ = [
    "BeliefNet",
    "CheckpointError",
    "FeatureEncoder",
    "FeatureSpec",
    "Guide",
    "NetConfig",
    "NetGreedyPolicy",
    "NetPrior",
    "NetValue",
    "NumpyNet",
    "belief_features",
    "guided_mcts",
    "load_checkpoint",
    "load_guide",
    "save_checkpoint",
]
