"""The learned layer: belief features, value/policy nets, targets, training, guided search."""

from hybridsa.learn.checkpoint import CheckpointError, load_checkpoint, save_checkpoint
from hybridsa.learn.features import FeatureEncoder, FeatureSpec, belief_features
from hybridsa.learn.guided import GuidedMCTS, NetGreedyPolicy, NetPrior, NetValue, load_guide, make_guided_mcts
from hybridsa.learn.nets import BeliefNet, NetConfig, NumpyNet

__all__ = ["BeliefNet", "CheckpointError", "FeatureEncoder", "FeatureSpec", "GuidedMCTS", "NetConfig",
           "NetGreedyPolicy", "NetPrior", "NetValue", "NumpyNet", "belief_features", "load_checkpoint",
           "load_guide", "make_guided_mcts", "save_checkpoint"]
