# Guided MCTS: the engine composed with the policy head as PUCT prior and the value head as leaf value.
# The checkpoint comes from python train/train.py (default: that run's directory for this domain);
# a missing one, or one trained on another domain / feature size, fails naming both.
defaults:
  - planner_schema
  - _self_

name: pomcp_guided
budget: 100
settings:
  max_depth: 20
  exploration: 20.0
  selection: puct
  reuse_tree: true
  final: visits
factory:
  _target_: hybridsa.learn.guided.guided_mcts
  backend: ${backend}     # eval.yaml: auto (compiled where it compiles: categorical beliefs) | python | compiled
  checkpoint: ${checkpoint}   # the run's checkpoint (eval.yaml): set it with checkpoint=PATH
  rollout_steps: 0      # policy-head rollout steps before the value head
  prior_mix: 0.1        # share of uniform mass mixed into the PUCT prior
  belief_at: node       # node: the net at each node's belief | root: at the root's, tabulated (compiles for all beliefs)
  root_prior: true      # belief_at=root under PUCT: the policy head at the root's belief as prior (false: uniform)
