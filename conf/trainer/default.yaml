# generate -> train -> evaluate; a few minutes on a 2-core CPU for Tiger.
defaults:
  - trainer_schema
  - _self_

iterations: 6
seed: 0
resume: false             # false: fresh run (an older one here moves to archive/) | true: continue the latest run | force: continue it with changed hyperparameters
workers: 0                # self-play jobs per batch, one worker process each (spawn, 1 torch thread); 0: in-process
executor: processes       # processes (a local pool) | submitit (trainer.submitit: local subprocesses or SLURM array tasks)
submitit:
  cluster: local          # local | slurm | debug
  folder: null            # null: <run dir>/submitit
  timeout_min: 60
  slurm_partition: null
  cpus_per_task: 1
  mem_gb: null
  slurm_array_parallelism: null
targets: auto             # exact | selfplay | auto (exact where the belief tree fits, plus self-play)
exact_max_entries: 200000
heldout_fraction: 0.2
selfplay_episodes: 8
selfplay_budget: 100
value_target: root
relabel_exact: true
exact_weight: 1.0          # target = w * exact + (1 - w) * search on self-play beliefs the exact tree holds
buffer_capacity: 20000
batch_size: 128
updates_per_iteration: 300
lr: 0.003
weight_decay: 0.0001
policy_weight: 1.0
eval_episodes: 20
eval_budget: 30
keep_checkpoints: 2
histograms: true
progress: true
search:
  max_depth: 10
  exploration: 20.0
  selection: puct
  reuse_tree: true
  final: visits
rollout_steps: 0
prior_mix: 0.1
threads: 1
belief_at: node          # guided self-play: the net at each node's belief (node) or the root's (root: compiled for all beliefs)
backend: auto            # self-play search (pure and guided): auto (compiled where it lowers) | python | compiled
