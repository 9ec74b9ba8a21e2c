# @package hydra.launcher
# The thesis's full protocols on a SLURM cluster: one job per swept setting, each
# running its episodes in eval.workers processes on one node. Set the partition (and account) of
# your cluster; the time limit covers the longest protocol below at the thesis's budgets, and a job killed
# at the limit is requeued and resumes its episodes.csv (max_num_timeout).
#
# Splitting a protocol into jobs: an experiment's own sweep (experiment.sweep) runs inside one job and
# overrides the same key given on the command line, so `-m domain.factory.n_f_d=1,2,3` would run the
# whole sweep in every job. Split by sweeping experiment.sweep itself, one dict per job (as below); each
# job's rows then carry their setting and `python eval/merge.py multirun/<name>` joins them.
#
# Ch.4 Fig. 2 (2000 runs per point, 3e6 trials per decision; regret by exact Q*: benchmarks/chapters/ch4_fig2_gap.py):
#   python eval/evaluate.py -m hydra/launcher=slurm_thesis hydra.launcher.partition=<p> \
#       experiment=ch4_uav_fig2 eval.episodes=2000 planner.budget=3000000 planner.settings.max_depth=12 eval.workers=16 \
#       'experiment.sweep={domain.factory.n_f_d:[1]},{domain.factory.n_f_d:[2]},{domain.factory.n_f_d:[3]},{domain.factory.n_f_d:[5]},{domain.factory.n_f_d:[7]},{domain.factory.n_f_d:[10]},{domain.factory.n_f_d:[13]}' \
#       hydra.sweep.dir=multirun/fig2_thesis
# Ch.4 Fig. 3 (model n_f^m = 7 vs the correct model, 2000 runs, 3e6 trials), one job per n_f^d:
#   python eval/evaluate.py -m hydra/launcher=slurm_thesis hydra.launcher.partition=<p> \
#       experiment=ch4_uav_fig3 eval.episodes=2000 planner.budget=3000000 eval.workers=16 \
#       'experiment.sweep={domain.factory.n_f_d:[1],domain.factory.n_f_m:[7,same]},{domain.factory.n_f_d:[2],domain.factory.n_f_m:[7,same]},...,{domain.factory.n_f_d:[13],domain.factory.n_f_m:[7,same]}' \
#       hydra.sweep.dir=multirun/fig3_thesis        (write the 13 dicts out)
# Ch.4 skill game Figs. 4-5 (3e5 trials; the thesis does not give games per point: 1000 here):
#   python eval/evaluate.py -m hydra/launcher=slurm_thesis hydra.launcher.partition=<p> \
#       experiment=ch4_skill_fig4 eval.episodes=1000 planner.budget=300000 eval.workers=16 \
#       'experiment.sweep={domain.factory.p_d:[0,10,20,30,40,50]},{domain.factory.p_d:[60,70,80,90,100]}' \
#       hydra.sweep.dir=multirun/fig4_thesis       (Fig. 5 likewise: experiment=ch4_skill_fig5, p_m:[50,same] in each dict)
# Ch.5 Table 1 (100 runs per row, the thesis's 20 s per decision on Grid5 and 90 s on SeaGrid; equal total time):
#   python eval/evaluate.py -m hydra/launcher=slurm_thesis hydra.launcher.partition=<p> \
#       experiment=ch5_grid5_hard,ch5_seagrid_strait eval.episodes=100 eval.workers=16 hydra.sweep.dir=multirun/ch5_thesis \
#       planner.budget=20.0      (90.0 for ch5_seagrid_strait: a second command; ~60 h of 16 cores at 90 s, so it
#                                 runs through requeues; ch5_report.py field RUN makes the table)
# Ch.6 Fig. 3a-c (250 runs, 2e5 trials per step), one job per n_t:
#   python eval/evaluate.py -m hydra/launcher=slurm_thesis hydra.launcher.partition=<p> \
#       experiment=ch6_uav eval.episodes=250 planner.budget=200000 eval.workers=16 \
#       'experiment.sweep={domain.factory.n_t:[2]},{domain.factory.n_t:[3]},{domain.factory.n_t:[4]},{domain.factory.n_t:[5]},{domain.factory.n_t:[6]},{domain.factory.n_t:[7]},{domain.factory.n_t:[8]},{domain.factory.n_t:[9]}' \
#       hydra.sweep.dir=multirun/ch6_thesis
# Ch.7 sequential tasks Fig. 3 (2 min per bid, joint HPP-MDP 1.5e5 trials per decision): parallel bids so each
# of the 2 robots gets the whole 120 s (planners/bidding.py: each gets min(workers, n)/n of the budget):
#   python eval/evaluate.py -m hydra/launcher=slurm_thesis hydra.launcher.partition=<p> \
#       experiment=ch7_seq_alpha eval.episodes=1000 planner.budget=120.0 planner.factory.parallel=true \
#       planner.factory.workers=2 baselines.joint_bamcp.budget=150000 eval.workers=8 \
#       'experiment.sweep={planner.factory.alpha:[0.0,0.1,0.2,0.3]},{planner.factory.alpha:[0.4,0.5,0.6]},{planner.factory.alpha:[0.7,0.8,0.9,1.0]}' \
#       hydra.sweep.dir=multirun/ch7_seq_thesis
# Ch.7 fixed path Figs. 5-6 (>= 100 maps, 2 min per bid, 4 robots bidding in parallel), 10 maps per job:
#   python eval/evaluate.py -m hydra/launcher=slurm_thesis hydra.launcher.partition=<p> \
#       experiment=ch7_nav_fixed_wide eval.episodes=10 planner.budget=120.0 planner.factory.parallel=true \
#       planner.factory.workers=4 eval.workers=4 \
#       'experiment.sweep={domain.factory.map_seed:[0,1,2,3,4,5,6,7,8,9]},{domain.factory.map_seed:[10,...,19]},...,{domain.factory.map_seed:[90,...,99]}' \
#       hydra.sweep.dir=multirun/ch7_navf_thesis   (write the lists out; ~42 h per job; then
#                                                 python benchmarks/chapters/ch7_pooled.py multirun/ch7_navf_thesis/merged)
# Ch.7 general grid Fig. 7 (k = 2..8 robots, 2 min per bid), one job per k and block of 5 maps:
#   python eval/evaluate.py -m hydra/launcher=slurm_thesis hydra.launcher.partition=<p> \
#       experiment=ch7_nav_general_wide eval.episodes=10 planner.budget=120.0 planner.factory.parallel=true \
#       planner.factory.workers=8 eval.workers=2 \
#       'experiment.sweep={domain.factory.num_robots:[2],domain.factory.map_seed:[0,1,2,3,4]},...,{domain.factory.num_robots:[8],domain.factory.map_seed:[25,26,27,28,29]}' \
#       hydra.sweep.dir=multirun/ch7_navg_thesis
#   python eval/merge.py multirun/<name>     # one episodes.csv, summary.json and figure
defaults:
  - submitit_slurm

timeout_min: 2880          # 48 h
cpus_per_task: 16          # = eval.workers x the planner's own workers
tasks_per_node: 1
mem_gb: 64
nodes: 1
max_num_timeout: 3         # a job killed at the limit is requeued and resumes its episodes.csv
array_parallelism: 64
