# POMCP as Silver & Veness (2010) ran it: the "smart" knowledge level in the tree and in rollouts (preferred actions
# with prior count 10 and the top value; rollouts uniform over the preferred actions, else the legal ones), UCB with
# exploration = the domain's reward range, search horizon = the discount's 0.01 horizon, 1 s per decision.
# Knowledge exists for RockSample and Tag (hybridsa/domains/rocksample_knowledge.py, tag_knowledge.py cite the
# source's GenerateLegal / GeneratePreferred); the belief is the problem's exact one (belief=particles: POMCP's
# particles, whose count it sets to the simulation count).
#   python eval/evaluate.py planner=pomcp_published domain=rocksample_7_8 experiment=standard_published
defaults:
  - planner_schema
  - _self_

name: pomcp_published
budget: 1.0             # seconds per decision (Table 1's protocol)
settings:
  max_depth: 90         # hybridsa.models.knowledge.discount_horizon(0.95): gamma^d < 0.01 first at d = 90
  exploration: 20.0     # replaced by the knowledge's reward range (auto_exploration): 20 RockSample, 10 Tag
  selection: ucb1
  reuse_tree: true
  final: q
factory:
  _target_: hybridsa.planners.make.mcts
  backend: ${backend}
  auto_exploration: true  # POMCP's AutoExploration: c = the simulator's RewardRange
  evaluator:
    _target_: hybridsa.planners.search.evaluators.RandomRollout
    batched: false        # the knowledge's rollout replaces the random one (both engines)
  knowledge:
    _target_: hybridsa.domains.knowledge.published_knowledge
    _partial_: true       # called with model=<the planning model>
    tree: preferred       # POMCP's treeknowledge 2 (smart)
    rollout: preferred    # rolloutknowledge 2 (smart)
    prior_count: 10       # SmartTreeCount
    prior_value: null     # null: the domain's top value, its largest one-step reward (10); the source's
                          # smarttreevalue option defaults to 1.0
