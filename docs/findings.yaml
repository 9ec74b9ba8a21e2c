# The README findings table ("The thesis's findings, checked"), one entry per row.
# Rendered by `python eval/findings_table.py --write` (hybridsa/experiments/findings.py); CI fails when the
# README differs (tests/experiments/test_findings_table.py). Every number in a row is pulled from the files
# its `values` name; templates use Python format fields ({name}, {points[x]}, {points.min:+.1f}).
# Verdicts are computed by the rule below from the `verdict.findings` claims:
#   better: the 95 % interval of the paired difference (claimed better - other) above 0;
#   equal:  a TOST at the 5 % level with the stated margin (absolute, or margin_rel x |a named value|).

rule: >-
  **How "reproduced?" is decided (one rule, applied to every row by `hybridsa/experiments/findings.py`).**
  A thesis claim "A beats B" holds at a point when the 95 % interval of the paired difference A − B lies above 0
  (where only unpaired 95 % intervals were recorded: when they are disjoint; where B's value is known exactly, the
  95 % interval of A's estimated value minus it); it is contradicted when the
  interval lies below 0. A claim "A matches B" holds when a TOST equivalence test at the 5 % level with the
  margin named in the row passes (an interval that merely contains 0 is not evidence of equality); it is
  contradicted when the 95 % interval excludes 0. A claim "A is no worse than B by more than Δ" holds when the
  one-sided test of A − B ≤ −Δ at the 5 % level rejects (the lower half of that TOST); it is contradicted when
  the 95 % interval lies below −Δ. **yes**: the claim holds at every point the thesis makes it for,
  on the thesis's protocol or with the deviations the row and its chapter page list; **partly**: it holds at some
  points or in some of the variants tried, and the row says which; **no**: it holds nowhere and is contradicted
  somewhere; **not shown**: the evidence is insufficient either way (intervals contain 0, the equivalence test
  fails or could not be computed, or no interval was recorded). Rows marked **new** measure something the thesis
  does not claim; **trend** rows check a growth claim, not a comparison of planners. The first budgets were quick
  protocols on a 2-core machine (10²–10⁴ simulations or 0.02–0.05 s per decision, against the thesis's 3×10⁵–3×10⁶
  trials and 20–120 s); rows F1, F2, F6, F10, F11 and F12 add points re-run at ≥ 30× those budgets or at the
  thesis's own, with fewer runs, as each row says; each chapter's page has the full commands and the reasons for
  every difference.

# What each cited file is (hybridsa/experiments/findings.py, source_kind): per-episode files (episodes*.csv[.gz]) are
# recomputed at render time, benchmarks/results/ files are committed benchmark outputs with their commands; every
# other cited file is listed here, as derived from committed episodes (with the command), as published reference
# values a row compares with (where from; no run of ours), or as transcribed (the raw episodes of a run of ours are
# not in the repository; why). The table's "data" column says which rows rest on transcribed files.
sources:
  derived:
    results/ch4/regret_uav_h12/summary.json: >-
      the run's own summary.json beside its committed episodes (V*: the exact solver's value at the start, which the
      run computes; the command is in results/ch4/regret_uav_h12/README.md)
    results/ch7/seed_budget_nav/pooled.json: >-
      python benchmarks/chapters/ch7_pooled.py results/ch7/seed_budget_nav --by-theta --json results/ch7/seed_budget_nav/pooled.json,
      from the committed episodes.csv beside it
  reference:
    results/ch7/thesis_fixed_path.json: the thesis's own fixed-path numbers (seed text, Ch.7 §6.2.3), quoted for F12
  transcribed: {}   # none left: every row recomputes from committed episodes

rows:
  - id: ch4_fig2
    chapter: "4 ([docs](docs/ch4.md))"
    thesis: "UAV Fig. 2: SO-SAS uses less petrol than both Feng et al. MDPs"
    command: >-
      python eval/evaluate.py experiment=ch4_uav_fig2 eval.episodes=2000 planner.budget=10000
      planner.settings.max_depth=12 eval.interleave=true hydra.run.dir=RUN (results/ch4/uav_fig2_1e4/README.md);
      python benchmarks/chapters/ch4_optimality_bound.py --horizon 20;
      python benchmarks/chapters/ch4_fig2_gap.py --budgets 1000 10000 100000 300000 1000000 3000000 --episodes 300 300 200 100 50 20;
      python benchmarks/chapters/ch4_fig2_gap.py --n-f N --budgets 100000 --episodes 50 --out benchmarks/results/ch4_fig2_gap_nfN.json
      (N = 1, 3, 5, 7, 10, 13) && python benchmarks/chapters/ch4_fig2_gap_by_nf.py --budget 100000 ...
    values:
      gap: {json: benchmarks/results/ch4_fig2_gap.json, key: saving_points}
      gnf: {json: benchmarks/results/ch4_fig2_gap_by_nf.json, key: points}
      det: {episodes: results/ch4/uav_fig2_1e4/episodes.csv.gz, paired: [sosas_pomcp, det_human_mdp], by: n_f_d}
      stoch: {episodes: results/ch4/uav_fig2_1e4/episodes.csv.gz, paired: [sosas_pomcp, stoch_human_mdp], by: n_f_d}
      so3: {episodes: results/ch4/uav_fig2_1e4/episodes.csv.gz, mean: sosas_pomcp@n_f_d=3}
      det3: {episodes: results/ch4/uav_fig2_1e4/episodes.csv.gz, mean: det_human_mdp@n_f_d=3}
      b1: {json: benchmarks/results/ch4_optimality_bound.json, where: {n_f: 1}, field: max_saving_vs_det}
      b2: {json: benchmarks/results/ch4_optimality_bound.json, where: {n_f: 2}, field: max_saving_vs_det}
    ours: >-
      2000 paired runs per point at 10⁴ simulations; SO-SAS − baseline petrol saving. vs the deterministic MDP:
      n_f = 1 {det[1]}, 2 {det[2]}, 3 {det[3]}, 5 {det[5]}, 7 {det[7]}, 10 {det[10]}, 13 {det[13]}
      (n_f = 3: {so3:.1f} vs {det3:.1f}); vs the stochastic MDP: {stoch.min:+.1f} … {stoch.max:+.1f}.
      Exact bound (H = 20): the largest possible saving over the deterministic MDP is {b1:.4f} at n_f = 1
      (Feng's policy is Bayes-optimal there) and {b2:.2f} at n_f = 2. Re-run at n_f = 2 up to the thesis's 3×10⁶
      simulations, measuring POMCP's regret exactly (the sum of exact Q* action gaps along its own decisions, H = 20):
      saving over the deterministic MDP {gap[1000]} at 10³, {gap[10000]} at 10⁴, {gap[100000]} at 10⁵,
      {gap[300000]} at 3×10⁵, {gap[1000000]} at 10⁶, {gap[3000000]} at 3×10⁶ simulations. POMCP finds about 70 % of
      the possible {b2:.2f}; the rest does not shrink past 10⁵ simulations. The same estimator at 10⁵ simulations for
      every n_f (50 episodes each, 200 at n_f = 2): saving n_f = 3 {gnf[3]}, 5 {gnf[5]}, 7 {gnf[7]}, 10 {gnf[10]},
      13 {gnf[13]}; at n_f = 1 {gnf[1]:.4f}, i.e. nothing (bound {b1:.4f})
    verdict:
      findings:
        - {claim: better, points: det, label: "vs det. MDP"}
        - {claim: better, points: gap, label: "n_f = 2 by exact regret, 10³–3×10⁶ sims"}
        - {claim: better, points: gnf, label: "n_f = 1…13 by exact regret at 10⁵ sims"}
        - {claim: better, points: stoch, label: "vs stoch. MDP"}
      note: "At n_f = 1 the claim is impossible in this model (proved: saving ≤ {b1:.4f}); the exact-regret point there passes the rule with a saving of {gnf[1].mean:.4f} petrol, which is nothing"

  - id: ch4_fig3
    chapter: "4"
    thesis: "UAV Fig. 3: with n_f^m = 7 the deterministic MDP is much worse than SO-SAS when n_f^d < 7"
    command: >-
      python eval/evaluate.py experiment=ch4_uav_fig3 eval.interleave=true hydra.run.dir=RUN && python -m
      hybridsa.experiments.paired RUN sosas_pomcp@n_f_m=7 det_human_mdp@n_f_m=7 --x n_f_d (results/ch4/uav_fig3/README.md);
      at 30×: the command in results/ch4/uav_fig3_3e4/README.md
    values:
      f3: {episodes: results/ch4/uav_fig3/episodes.csv.gz, paired: [sosas_pomcp@n_f_m=7, det_human_mdp@n_f_m=7], by: n_f_d, x_in: [1, 2, 3, 4, 5, 6]}
      f3all: {episodes: results/ch4/uav_fig3/episodes.csv.gz, paired: [sosas_pomcp@n_f_m=7, det_human_mdp@n_f_m=7], by: n_f_d}
      d7: {episodes: results/ch4/uav_fig3/episodes.csv.gz, mean: "det_human_mdp@n_f_d=1,n_f_m=7"}
      s7: {episodes: results/ch4/uav_fig3/episodes.csv.gz, mean: "sosas_pomcp@n_f_d=1,n_f_m=7"}
      sc: {episodes: results/ch4/uav_fig3/episodes.csv.gz, mean: "sosas_pomcp@n_f_d=1,n_f_m=same"}
      f30: {episodes: results/ch4/uav_fig3_3e4/episodes.csv.gz, paired: [sosas_pomcp@n_f_m=7, det_human_mdp@n_f_m=7], by: n_f_d, x_in: [1, 2, 3, 4, 5, 6]}
      f30all: {episodes: results/ch4/uav_fig3_3e4/episodes.csv.gz, paired: [sosas_pomcp@n_f_m=7, det_human_mdp@n_f_m=7], by: n_f_d}
    ours: >-
      200 paired runs per point, 10³ simulations; petrol saved by SO-SAS(7) over det(7), by n_f^d: {f3:+.1f}.
      At n_f^d = 1 (returns = −petrol): det(7) {d7:.1f}, SO-SAS(7) {s7:.1f}, SO-SAS with the correct model {sc:.1f}.
      Above 7: n_f^d = 8 {f3all[8]}, 10 {f3all[10]}, 12 {f3all[12]}, 13 {f3all[13]}.
      Re-run at 3×10⁴ simulations (30×, compiled, 200 paired runs): {f30:+.1f}; above 7: n_f^d = 8 {f30all[8]},
      13 {f30all[13]}
    verdict:
      findings:
        - {claim: better, points: f3, label: "n_f^d = 1…6 at 10³"}
        - {claim: better, points: f30, label: "n_f^d = 1…6 at 3×10⁴"}

  - id: ch4_skill_fig4
    chapter: "4"
    thesis: "Skill game Fig. 4 (p_m = p_d): SO-SAS beats the MDP at p_d = 25, 50, 75 % and matches it at 0 and 100 %"
    command: >-
      python eval/evaluate.py experiment=ch4_skill_fig5
      'experiment.sweep={domain.factory.p_d:[0,25,50,75,100],domain.factory.p_m:[50,same]}' eval.workers=2
      hydra.run.dir=RUN (results/ch4/skill_figs45/README.md)
    values:
      b: {episodes: results/ch4/skill_figs45/episodes.csv.gz, paired: [sosas_pomcp@p_m=same, mdp@p_m=same], by: p_d, x_in: [25, 50, 75]}
      e: {episodes: results/ch4/skill_figs45/episodes.csv.gz, paired: [sosas_pomcp@p_m=same, mdp@p_m=same], by: p_d, x_in: [0, 100]}
      # the headroom at each extreme: the MDP with the right population model minus the MDP with the 50 % one
      # (clairvoyant minus θ-blind: what knowing the population is worth); the control is that θ-blind MDP
      h0: {episodes: results/ch4/skill_figs45/episodes.csv.gz, headroom: ["mdp@p_m=same,p_d=0", "mdp@p_m=50,p_d=0"], share: 0.02}
      h100: {episodes: results/ch4/skill_figs45/episodes.csv.gz, headroom: ["mdp@p_m=same,p_d=100", "mdp@p_m=50,p_d=100"], share: 0.02}
      c: {episodes: results/ch4/skill_figs45/episodes.csv.gz, paired: [mdp@p_m=50, mdp@p_m=same], by: p_d, x_in: [0, 100]}
    ours: >-
      **Simulated stand-in**, 300 games per point, 10³ simulations per shot; paired SO-SAS − MDP pigs hit: 25 % {b[25]},
      50 % {b[50]}, 75 % {b[75]}; 0 % {e[0]:.3f}, 100 % {e[100]}. Equality margin 2 % of the headroom (the
      MDP with the right population model minus the MDP with the 50 % one): {h0:.3g} pigs at 0 %, {h100:.3g} at
      100 %; the control, that 50 % MDP against the right one, must fail: 0 % {c[0]:.3f}, 100 % {c[100]}
    verdict:
      findings:
        - {claim: better, points: b, label: "better at 25/50/75 %"}
        - claim: equal
          points: e
          control: c
          margins: {"0": h0, "100": h100}
          label: "equal at 0/100 % (margin 2 % of the headroom; control the 50 % MDP)"

  - id: ch4_skill_fig5
    chapter: "4"
    thesis: "Skill game Fig. 5 (p_m = 50 %): SO-SAS beats the MDP for every p_d and matches SO-SAS with p_m = p_d"
    command: >-
      the run of F3 (results/ch4/skill_figs45/README.md)
    values:
      b: {episodes: results/ch4/skill_figs45/episodes.csv.gz, paired: [sosas_pomcp@p_m=50, mdp@p_m=50], by: p_d}
      e: {episodes: results/ch4/skill_figs45/episodes.csv.gz, paired: [sosas_pomcp@p_m=50, sosas_pomcp@p_m=same], by: p_d, x_in: [0, 100]}
      h0: {episodes: results/ch4/skill_figs45/episodes.csv.gz, headroom: ["mdp@p_m=same,p_d=0", "mdp@p_m=50,p_d=0"], share: 0.02}
      h100: {episodes: results/ch4/skill_figs45/episodes.csv.gz, headroom: ["mdp@p_m=same,p_d=100", "mdp@p_m=50,p_d=100"], share: 0.02}
      c: {episodes: results/ch4/skill_figs45/episodes.csv.gz, paired: [mdp@p_m=50, mdp@p_m=same], by: p_d, x_in: [0, 100]}
    ours: >-
      **Simulated stand-in**, 300 games per point; paired SO-SAS(50) − MDP(50): {b}. SO-SAS(50) − SO-SAS(p_d):
      0 % {e[0]}, 100 % {e[100]}: the wrong prior costs a shot at the extremes. Margin 2 % of the headroom, as in
      F3: {h0:.3g} and {h100:.3g} pigs
    verdict:
      findings:
        - {claim: better, points: b, label: "beats MDP(50)"}
        - claim: equal
          points: e
          control: c
          margins: {"0": h0, "100": h100}
          label: "matches SO-SAS(p_d) at 0/100 % (margin 2 % of the headroom; control the 50 % MDP)"

  - id: ch4_regret
    chapter: "4"
    thesis: "POMCP optimality gap (truncated UAV, exact solver)"
    command: >-
      python eval/evaluate.py experiment=guided_vs_pure domain=uav_h12 checkpoint=results/learned/uav_h12_pi_net.pt
      ... (the command of results/ch4/regret_uav_h12/README.md: pure POMCP at 10 ... 10⁴ simulations with
      experiment=regret_uav_h12's settings, the exact policy, 500 worlds)
    values:
      v: {json: results/ch4/regret_uav_h12/summary.json, list: reference, where: {domain: uav_h12}, field: value}
      r:
        concat:
          - {episodes: results/ch4/regret_uav_h12/episodes.csv.gz, paired: [exact, "pomcp@budget=10"], x: 10}
          - {episodes: results/ch4/regret_uav_h12/episodes.csv.gz, paired: [exact, "pomcp@budget=30"], x: 30}
          - {episodes: results/ch4/regret_uav_h12/episodes.csv.gz, paired: [exact, "pomcp@budget=100"], x: 100}
          - {episodes: results/ch4/regret_uav_h12/episodes.csv.gz, paired: [exact, "pomcp@budget=1000"], x: 1000}
          - {episodes: results/ch4/regret_uav_h12/episodes.csv.gz, paired: [exact, "pomcp@budget=10000"], x: 10000}
      above: {count: [r], where: above}
      below: {count: [r], where: below}
    ours: >-
      V* = {v:.2f}; POMCP's regret, the exact policy's return minus POMCP's on the same 500 worlds (paired):
      {r[10]:+.2f} at 10 simulations, {r[30]:+.2f} at 30, {r[100]:+.2f} at 100, {r[1000]:+.2f} at 10³,
      {r[10000]:+.2f} at 10⁴
    verdict:
      label: new
      text: "beyond the thesis; the regret's 95 % interval lies above 0 at {above:.0f} of the 5 budgets (POMCP measurably
        worse than the exact policy) and below 0 at {below:.0f}"

  - id: ch5_hp2
    chapter: "5 ([docs](docs/ch5.md))"
    thesis: "HP² beats BAMCP-G / BAMCP-PF on Grid5 and SeaGrid at equal time"
    command: >-
      python eval/evaluate.py experiment=ch5_seagrid_strait_leaves planner.budget=B eval.episodes=100
      eval.workers=2 hydra.run.dir=RUN && python eval/ch5_report.py field RUN (B = 0.05, 0.2; and
      experiment=ch5_grid5_hard_leaves); the long budgets: results/ch5/compiled_150/README.md;
      python benchmarks/chapters/ch5_seed_budgets.py
    values:
      s1g: {episodes: results/ch5/compiled_005/ch5_seagrid_strait/episodes.csv.gz, paired: [hp2, "bamcp_g_thesis_M*"]}
      s1p: {episodes: results/ch5/compiled_005/ch5_seagrid_strait/episodes.csv.gz, paired: [hp2, "bamcp_pf_thesis_M*"]}
      s2g: {episodes: results/ch5/compiled_020/ch5_seagrid_strait/episodes.csv.gz, paired: [hp2, "bamcp_g_thesis_M*"]}
      s2p: {episodes: results/ch5/compiled_020/ch5_seagrid_strait/episodes.csv.gz, paired: [hp2, "bamcp_pf_thesis_M*"]}
      g1g: {episodes: results/ch5/compiled_005/ch5_grid5_hard/episodes.csv.gz, paired: [hp2, "bamcp_g_thesis_M*"]}
      g1p: {episodes: results/ch5/compiled_005/ch5_grid5_hard/episodes.csv.gz, paired: [hp2, "bamcp_pf_thesis_M*"]}
      g2g: {episodes: results/ch5/compiled_020/ch5_grid5_hard/episodes.csv.gz, paired: [hp2, "bamcp_g_thesis_M*"]}
      g2p: {episodes: results/ch5/compiled_020/ch5_grid5_hard/episodes.csv.gz, paired: [hp2, "bamcp_pf_thesis_M*"]}
      g3g: {episodes: results/ch5/compiled_150/ch5_grid5_hard/episodes.csv.gz, paired: [hp2, "bamcp_g_thesis_M*"]}
      g3p: {episodes: results/ch5/compiled_150/ch5_grid5_hard/episodes.csv.gz, paired: [hp2, "bamcp_pf_thesis_M*"]}
      g3h: {episodes: results/ch5/compiled_150/ch5_grid5_hard/episodes.csv.gz, mean: hp2, column: simulations}
      g4g: {episodes: results/ch5/compiled_500/ch5_grid5_hard/episodes.csv.gz, paired: [hp2, "bamcp_g_thesis_M*"]}
      g4p: {episodes: results/ch5/compiled_500/ch5_grid5_hard/episodes.csv.gz, paired: [hp2, "bamcp_pf_thesis_M*"]}
      g4h: {episodes: results/ch5/compiled_500/ch5_grid5_hard/episodes.csv.gz, mean: hp2, column: simulations}
      seedg4: {json: benchmarks/results/ch5_seed_budgets.json, list: rows, where: {field: grid5_hard, budget_s: 5.0}, field: ours_over_seed}
      s3g: {episodes: results/ch5/compiled_150/ch5_seagrid_strait/episodes.csv.gz, paired: [hp2, "bamcp_g_thesis_M*"]}
      s3p: {episodes: results/ch5/compiled_150/ch5_seagrid_strait/episodes.csv.gz, paired: [hp2, "bamcp_pf_thesis_M*"]}
      s3h: {episodes: results/ch5/compiled_150/ch5_seagrid_strait/episodes.csv.gz, mean: hp2, column: simulations}
      s3q: {episodes: results/ch5/compiled_150/ch5_seagrid_strait/episodes.csv.gz, mean: bamcp_pf_thesis_M400, column: simulations}
      s4g: {episodes: results/ch5/compiled_500/ch5_seagrid_strait/episodes.csv.gz, paired: [hp2, "bamcp_g_thesis_M*"]}
      s4p: {episodes: results/ch5/compiled_500/ch5_seagrid_strait/episodes.csv.gz, paired: [hp2, "bamcp_pf_thesis_M*"]}
      s4h: {episodes: results/ch5/compiled_500/ch5_seagrid_strait/episodes.csv.gz, mean: hp2, column: simulations}
      s4q: {episodes: results/ch5/compiled_500/ch5_seagrid_strait/episodes.csv.gz, mean: bamcp_pf_thesis_M400, column: simulations}
      seeds4: {json: benchmarks/results/ch5_seed_budgets.json, list: rows, where: {field: seagrid_strait, budget_s: 5.0}, field: ours_over_seed}
      seedg3: {json: benchmarks/results/ch5_seed_budgets.json, list: rows, where: {field: grid5_hard, budget_s: 1.5}, field: ours_over_seed}
      seeds3: {json: benchmarks/results/ch5_seed_budgets.json, list: rows, where: {field: seagrid_strait, budget_s: 1.5}, field: ours_over_seed}
      g2h: {episodes: results/ch5/compiled_020/ch5_grid5_hard/episodes.csv.gz, mean: hp2, column: simulations}
      g2q: {episodes: results/ch5/compiled_020/ch5_grid5_hard/episodes.csv.gz, mean: bamcp_pf_thesis_M500, column: simulations}
      s1h: {episodes: results/ch5/compiled_005/ch5_seagrid_strait/episodes.csv.gz, mean: hp2, column: simulations}
      s1q: {episodes: results/ch5/compiled_005/ch5_seagrid_strait/episodes.csv.gz, mean: bamcp_pf_thesis_M500, column: simulations}
      s2h: {episodes: results/ch5/compiled_020/ch5_seagrid_strait/episodes.csv.gz, mean: hp2, column: simulations}
      s2q: {episodes: results/ch5/compiled_020/ch5_seagrid_strait/episodes.csv.gz, mean: bamcp_pf_thesis_M500, column: simulations}
      s2f: {episodes: results/ch5/compiled_020/ch5_seagrid_strait/episodes.csv.gz, mean: hp2, column: failed}
      s2c: {episodes: results/ch5/compiled_020/ch5_seagrid_strait/episodes.csv.gz, mean: hp2}
      s2b: {episodes: results/ch5/compiled_020/ch5_seagrid_strait/episodes.csv.gz, mean: theta_blind}
      s2k: {episodes: results/ch5/compiled_020/ch5_seagrid_strait/episodes.csv.gz, mean: clairvoyant}
      tg: {episodes: results/ch5/strait_30x/episodes.csv, paired: [hp2, "bamcp_g_thesis_M*"]}
      tp: {episodes: results/ch5/strait_30x/episodes.csv, paired: [hp2, "bamcp_pf_thesis_M*"]}
      seedb: {json: benchmarks/results/ch5_seed_budgets.json, list: rows, where: {field: seagrid_strait, budget_s: 0.2}, field: seed_sims_per_decision_at_python_rate}
      seedg: {json: benchmarks/results/ch5_seed_budgets.json, list: rows, where: {field: grid5_hard, budget_s: 0.05}, field: seed_sims_per_decision_at_python_rate}
      # the compiled points, counted (the note's numbers)
      nall: {count: [s1g, s1p, s2g, s2p, s3g, s3p, s4g, s4p, g1g, g1p, g2g, g2p, g3g, g3p, g4g, g4p]}
      nup: {count: [s1g, s1p, s2g, s2p, s3g, s3p, s4g, s4p, g1g, g1p, g2g, g2p, g3g, g3p, g4g, g4p], where: above}
      ndown: {count: [s1g, s1p, s2g, s2p, s3g, s3p, s4g, s4p, g1g, g1p, g2g, g2p, g3g, g3p, g4g, g4p], where: below}
    ours: >-
      On fields where learning θ is worth 26 % (SeaGrid strait) and 45 % (Grid5-hard) of the clairvoyant cost; equal
      total time per decision (belief update + root sampling + search), the thesis's BAMCP-G / -PF at every M, the same
      θ-free value leaf, compiled beliefs (root samples drawn inside the search), 100 paired runs per point.
      Particle cost − HP² cost (positive: HP² cheaper), strait at 0.05 s: BAMCP-G {s1g.min:+.2f} … {s1g.max:+.2f},
      BAMCP-PF {s1p.min:+.2f} … {s1p.max:+.2f}; at 0.2 s: BAMCP-G {s2g.min:+.2f} … {s2g.max:+.2f}, BAMCP-PF
      {s2p.min:+.2f} … {s2p.max:+.2f}; Grid5-hard at 0.05 s: BAMCP-G {g1g.min:+.2f} … {g1g.max:+.2f}, BAMCP-PF
      {g1p.min:+.2f} … {g1p.max:+.2f}; at 0.2 s: BAMCP-G {g2g.min:+.2f} … {g2g.max:+.2f}, BAMCP-PF {g2p.min:+.2f} …
      {g2p.max:+.2f} (HP² {g2h:,.0f} simulations per decision against {g2q:,.0f} for PF M = 500); at 1.5 s, on 60 fresh
      seeds against the best M of each method at 0.2 s: BAMCP-G M = 500 {g3g[500]}, BAMCP-PF M = 50 {g3p[50]} (HP²
      {g3h:,.0f} simulations per decision, {seedg3:.1f}× the thesis's 20 s at our Python engine's rate); the strait at
      1.5 s, likewise: BAMCP-G M = 200 {s3g[200]}, BAMCP-PF M = 400 {s3p[400]} (HP² {s3h:,.0f} simulations per decision,
      PF {s3q:,.0f}, {seeds3:.2f}× the thesis's 90 s at our Python engine's rate); Grid5-hard at 5 s, 30 fresh seeds:
      BAMCP-G M = 500 {g4g[500]}, BAMCP-PF M = 50 {g4p[50]} (HP² {g4h:,.0f} simulations per decision, {seedg4:.1f}× the
      thesis's 20 s); the strait at 5 s, 30 fresh seeds: BAMCP-G M = 200 {s4g[200]}, BAMCP-PF M = 400 {s4p[400]} (HP²
      {s4h:,.0f} simulations per decision, PF {s4q:,.0f}, {seeds4:.2f}× the thesis's 90 s). HP² runs {s1h:,.0f} simulations per decision at 0.05 s and {s2h:,.0f} at 0.2 s
      on the strait, against {s1q:,.0f} and {s2q:,.0f} for PF M = 500; at 0.2 s it fails {s2f:.0%} of runs (cost
      {s2c.abs:.1f}; θ-blind {s2b.abs:.1f}, clairvoyant {s2k.abs:.1f}). The thesis's 90 s (SeaGrid) and 20 s (Grid5) are
      about {seedb:,.0f} and {seedg:,.0f} simulations per decision at our Python engine's rate (the thesis gives no
      counts). An older 1.5 s point, root samples drawn in Python (31 paired runs, M = 500): BAMCP-G {tg[500]},
      BAMCP-PF {tp[500]}
    verdict:
      findings:
        - {claim: better, points: s1g, label: "strait G, 0.05 s"}
        - {claim: better, points: s1p, label: "strait PF, 0.05 s"}
        - {claim: better, points: s2g, label: "strait G, 0.2 s"}
        - {claim: better, points: s2p, label: "strait PF, 0.2 s"}
        - {claim: better, points: g1g, label: "Grid5-hard G, 0.05 s"}
        - {claim: better, points: g1p, label: "Grid5-hard PF, 0.05 s"}
        - {claim: better, points: g2g, label: "Grid5-hard G, 0.2 s"}
        - {claim: better, points: g2p, label: "Grid5-hard PF, 0.2 s"}
        - {claim: better, points: g3g, label: "Grid5-hard G, 1.5 s"}
        - {claim: better, points: g3p, label: "Grid5-hard PF, 1.5 s"}
        - {claim: better, points: g4g, label: "Grid5-hard G, 5 s"}
        - {claim: better, points: g4p, label: "Grid5-hard PF, 5 s"}
        - {claim: better, points: s3g, label: "strait G, 1.5 s"}
        - {claim: better, points: s3p, label: "strait PF, 1.5 s"}
        - {claim: better, points: s4g, label: "strait G, 5 s"}
        - {claim: better, points: s4p, label: "strait PF, 5 s"}
        - {claim: better, points: tg, label: "strait G at 1.5 s (Python-side sampling)"}
        - {claim: better, points: tp, label: "strait PF at 1.5 s (Python-side sampling)"}
      note: "With the exact belief compiled, HP² gets 0.8–0.9× the particle rows' simulations per decision (a root draw from the polynomial costs more than one from the particles). Of the {nall:.0f} compiled points, {nup:.0f} intervals lie above 0 and {ndown:.0f} below; chance alone puts 2.5 % of points above 0 when there is no difference ({nall:.0f} × 0.025 expected). The thesis's claim is not shown: its margin in the thesis came from particle sets that rarely lie near the true MDP, which these fields do not produce at M ≥ 100 (docs/ch5.md, How peaked the likelihood is)"

  - id: ch5_value
    chapter: "5"
    thesis: "(beyond the thesis) how much learning θ is worth, and how much of it BAMCP takes"
    command: >-
      python benchmarks/chapters/ch5_value_of_learning.py --worlds 200; the ch5_hp2 runs (compiled beliefs, 0.05 s) and
      python eval/evaluate.py experiment=ch5_weather hydra.run.dir=RUN && python eval/ch5_report.py field RUN
      (and experiment=ch5_sa_simplex)
    values:
      vs: {json: benchmarks/results/ch5_value_of_learning.json, key: seagrid_strait.value_of_learning.blind_stationary.ratio}
      vg: {json: benchmarks/results/ch5_value_of_learning.json, key: grid5_hard.value_of_learning.blind_stationary.ratio}
      gh: {episodes: results/ch5/compiled_005/ch5_grid5_hard/episodes.csv.gz, mean: hp2}
      gc: {episodes: results/ch5/compiled_005/ch5_grid5_hard/episodes.csv.gz, mean: clairvoyant}
      gb: {episodes: results/ch5/compiled_005/ch5_grid5_hard/episodes.csv.gz, mean: theta_blind_best}
      glearn: {episodes: results/ch5/compiled_005/ch5_grid5_hard/episodes.csv.gz, paired: [hp2, theta_blind_best]}
      glearn2: {episodes: results/ch5/compiled_020/ch5_grid5_hard/episodes.csv.gz, paired: [hp2, theta_blind_best]}
      slearn: {episodes: results/ch5/compiled_005/ch5_seagrid_strait/episodes.csv.gz, paired: [hp2, theta_blind]}
      slearn2: {episodes: results/ch5/compiled_020/ch5_seagrid_strait/episodes.csv.gz, paired: [hp2, theta_blind]}
      slearn3: {episodes: results/ch5/compiled_150/ch5_seagrid_strait/episodes.csv.gz, paired: [hp2, theta_blind]}
      glearn3: {episodes: results/ch5/compiled_150/ch5_grid5_hard/episodes.csv.gz, paired: [hp2, theta_blind_best]}
      glearn4: {episodes: results/ch5/compiled_500/ch5_grid5_hard/episodes.csv.gz, paired: [hp2, theta_blind_best]}
      slearn4: {episodes: results/ch5/compiled_500/ch5_seagrid_strait/episodes.csv.gz, paired: [hp2, theta_blind]}
      wlearn: {episodes: results/ch5/ch5_weather_episodes.csv.gz, paired: [hp2, theta_blind_best]}
      alearn: {episodes: results/ch5/ch5_sa_simplex_episodes.csv.gz, paired: [hp2, theta_blind_best]}
    ours: >-
      Value of learning θ (best θ-blind − clairvoyant cost, over the clairvoyant cost; exact, 200 prior draws):
      SeaGrid strait {vs:.1%}, Grid5-hard {vg:.1%}. θ-blind cost − HP² cost, 100 paired runs: Grid5-hard
      {glearn[0]} at 0.05 s (HP² {gh.abs:.1f}, best θ-blind {gb.abs:.1f}, clairvoyant {gc.abs:.1f}), {glearn2[0]} at 0.2 s
      {glearn3[0]} at 1.5 s (60 fresh seeds) and {glearn4[0]} at 5 s (30 fresh seeds); strait (prior-mean θ-blind) {slearn[0]} at 0.05 s, {slearn2[0]} at
      0.2 s, {slearn3[0]} at 1.5 s (60 fresh seeds) and {slearn4[0]} at 5 s (30 fresh seeds); weather {wlearn[0]} (every planner
      takes the θ-blind route); §5.2 simplex {alearn[0]}
    verdict: {label: new, text: "beyond the thesis; see the intervals: BAMCP beats the θ-blind policy only where its interval is above 0"}

  - id: ch5_lincomb
    chapter: "5"
    thesis: "§4.1: an SO-SAS cannot represent a human who is 0.625·MC₁ + 0.375·MC₂; the simplex HP²-MDP can"
    command: >-
      python eval/evaluate.py experiment=ch5_lincomb_41 hydra.run.dir=RUN && python eval/ch5_report.py field RUN;
      python benchmarks/chapters/ch5_lincomb_41.py
    values:
      d: {episodes: results/ch5/ch5_lincomb_41_episodes.csv.gz, paired: [hp2, sosas], by: robot_cost}
      col: {json: benchmarks/results/ch5_lincomb_41.json, list: collapse, where: {n: 100}, field: sosas_P_collapsed}
      mean: {json: benchmarks/results/ch5_lincomb_41.json, list: collapse, where: {n: 100}, field: simplex_E_mean_theta1}
    ours: >-
      Exact: after 100 observations the SO-SAS belief has collapsed (max B > 0.99) in {col:.0%} of runs while the
      simplex posterior mean of θ₁ is {mean:.3f} (true 0.625). BAMCP with each model, 200 paired runs, 0.02 s per
      decision: SO-SAS cost − simplex HP² cost at robot_cost 2.0 {d[2.0]}, at 3.2 {d[3.2]}
    verdict:
      findings:
        - {claim: better, points: d, label: "simplex HP² vs SO-SAS"}

  - id: ch5_scaling
    chapter: "5 ([docs](docs/beliefs.md))"
    thesis: "particles need exponentially many samples in N"
    command: python benchmarks/speed/belief_scaling.py
    values:
      m1: {json: benchmarks/results/belief_scaling.json, list: rows, where: {family: separable, N: 1, t: 200}, field: WeightedParticles.M}
      m3: {json: benchmarks/results/belief_scaling.json, list: rows, where: {family: separable, N: 3, t: 200}, field: WeightedParticles.M}
      m6: {json: benchmarks/results/belief_scaling.json, list: rows, where: {family: separable, N: 6, t: 200}, field: WeightedParticles.M}
      e6: {json: benchmarks/results/belief_scaling.json, list: rows, where: {family: separable, N: 6, t: 200}, field: polynomial.err}
    ours: >-
      separable family, t = 200, error target 0.01: BAMCP-G's M* = {m1:.0f} at N = 1, {m3:.0f} at N = 3, more than
      {m6:.0f} at N = 6 (budget ran out); the factored exact belief's error {e6:.0e} at N = 6
    verdict: {label: "yes (trend)", text: "dense coupled polynomials grow too (docs/beliefs.md)"}

  - id: ch6
    chapter: "6 ([docs](docs/ch6.md))"
    thesis: "Fig. 3a–c: six comparisons of cont-MOMDP (n_m = n_t, 2, 9) and BA-MOMDP"
    command: >-
      python eval/evaluate.py experiment=ch6_uav eval.episodes=250 planner.budget=500 eval.interleave=true
      hydra.run.dir=RUN && python eval/ch6_figures.py RUN (results/ch6/main/README.md)
    values:
      a1: {episodes: results/ch6/main/episodes.csv.gz, paired: [cont_momdp_nt, ba_momdp], by: n_t, x_in: [2, 3]}
      a2: {episodes: results/ch6/main/episodes.csv.gz, paired: [cont_momdp_nt, ba_momdp], by: n_t, x_in: [6, 7, 8, 9]}
      b1: {episodes: results/ch6/main/episodes.csv.gz, paired: [cont_momdp_n2, ba_momdp], by: n_t, x_in: [2, 3]}
      b2: {episodes: results/ch6/main/episodes.csv.gz, paired: [ba_momdp, cont_momdp_n2], by: n_t, x_in: [4, 5, 6, 7, 8, 9]}
      c1: {episodes: results/ch6/main/episodes.csv.gz, paired: [ba_momdp, cont_momdp_n9], by: n_t, x_in: [2, 3, 4]}
      c2: {episodes: results/ch6/main/episodes.csv.gz, paired: [ba_momdp, cont_momdp_n9], by: n_t, x_in: [6, 7, 8, 9]}
      ctl: {episodes: results/ch6/main/episodes.csv.gz, paired: [cont_momdp_n2, cont_momdp_nt], by: n_t, x_in: [6, 7, 8, 9]}
      m6: {episodes: results/ch6/main/episodes.csv.gz, headroom: ["cont_momdp_nt@n_t=6", "cont_momdp_n2@n_t=6"], share: 0.02}
      m7: {episodes: results/ch6/main/episodes.csv.gz, headroom: ["cont_momdp_nt@n_t=7", "cont_momdp_n2@n_t=7"], share: 0.02}
      m8: {episodes: results/ch6/main/episodes.csv.gz, headroom: ["cont_momdp_nt@n_t=8", "cont_momdp_n2@n_t=8"], share: 0.02}
      m9: {episodes: results/ch6/main/episodes.csv.gz, headroom: ["cont_momdp_nt@n_t=9", "cont_momdp_n2@n_t=9"], share: 0.02}
      d3: {episodes: results/ch6/main/episodes.csv.gz, paired: [cont_momdp_nt, cont_momdp_n2], by: n_t, x_in: [3]}
      bc: {episodes: results/ch6/budget_curve/episodes_a.csv.gz, paired: [cont_momdp_nt, cont_momdp_n2], by: budget}
      bc2: {episodes: results/ch6/budget_curve/episodes_b.csv.gz, paired: [cont_momdp_nt, cont_momdp_n2], by: budget}
      bc3: {episodes: results/ch6/budget_curve/episodes_c.csv.gz, paired: [cont_momdp_nt, cont_momdp_n2], by: budget}
      k: {episodes: results/ch6/budget_check/episodes.csv.gz, paired: ["cont_momdp_nt@budget=5000", "cont_momdp_nt@budget=500"], x: "n_t = 3"}
    ours: >-
      250 paired runs per point, 500 trials (thesis 200,000); paired A − B by n_t: (a) low n_t {a1:.1f}; higher n_t
      {a2:.1f}. (b) n_t = 2, 3 {b1:.1f}; n_t > 3 {b2:.1f}. (c) n_t < 5 {c1:.1f}; n_t > 5 {c2:.1f}. At n_t = 3 the
      correct model against n_m = 2: {d3:.1f}, not separated; ten times the trials at n_t = 3 (150 paired runs, 5000 −
      500) {k:.1f}. Budget curve at n_t = 3 on the compiled engine, paired
      (n_m = n_t) − (n_m = 2): {bc[500]} at 500, {bc[2000]} at 2,000, {bc[5000]} at 5,000, {bc[20000]} at 2×10⁴,
      {bc[50000]} at 5×10⁴ trials (200 runs each), and {bc2[200000]} at the thesis's 2×10⁵ (100 runs): the point
      estimate favours the correct model at every budget but 5×10⁴, separated at 2,000, 5,000 and 2×10⁵ only, with
      no trend in the budget; the intervals (±10–15) are set by the number of runs. With 5,000 paired runs at 2,000 trials: {bc3[2000]}, so the correct model is better at
      n_t = 3 and the earlier reversal was noise
    verdict:
      findings:
        - {claim: better, points: a1, label: "(a) low"}
        - claim: equal
          points: a2
          margins: {"6": m6, "7": m7, "8": m8, "9": m9}
          control: ctl
          label: "(a) similar (margin 2 % of the headroom; control n_m = 2 against n_m = n_t)"
        - {claim: better, points: b1, label: "(b) low"}
        - {claim: better, points: b2, label: "(b) n_t > 3"}
        - {claim: better, points: c1, label: "(c) n_t < 5"}
        - claim: equal
          points: c2
          margins: {"6": m6, "7": m7, "8": m8, "9": m9}
          control: ctl
          label: "(c) similar (margin 2 % of the headroom; control n_m = 2 against n_m = n_t)"
      note: >-
        Equality margin at each n_t: 2 % of the headroom there, the value of knowing the drift (cont-MOMDP with
        n_m = n_t minus n_m = 2, whose policy retires the human after one task): {m6:.2f}, {m7:.2f}, {m8:.2f} and
        {m9:.2f} petrol at n_t = 6 … 9; the control, n_m = 2 against n_m = n_t, must fail it: {ctl:.1f}

  - id: ch7_seq
    chapter: "7 ([docs](docs/ch7.md))"
    thesis: "bidding matches the joint HPP-MDP at α ∈ [0.4, 0.6]"
    command: >-
      python eval/evaluate.py experiment=ch7_seq_alpha eval.workers=2 eval.interleave=true hydra.run.dir=RUN and
      experiment=ch7_seq_headroom (results/ch7/seq_alpha/README.md, results/ch7/seq_headroom/README.md); the thesis's
      budgets: results/ch7/seed_budget
    values:
      d: {episodes: results/ch7/seq_alpha/episodes.csv.gz, paired: [bidding, joint_bamcp], by: alpha, x_in: [0.4, 0.5, 0.6]}
      hi: {episodes: results/ch7/seq_alpha/episodes.csv.gz, paired: ["bidding@alpha=1.0", "bidding@alpha=0.5"]}
      h: {episodes: results/ch7/seq_headroom/episodes.csv.gz, headroom: [joint_bamcp_10000, joint_bamcp_100], share: 0.02}
      hd: {episodes: results/ch7/seq_headroom/episodes.csv.gz, paired: [joint_bamcp_10000, joint_bamcp_100]}
      c: {episodes: results/ch7/seq_headroom/episodes.csv.gz, paired: [joint_bamcp_100, joint_bamcp_10000]}
      bj: {episodes: results/ch7/seq_headroom/episodes.csv.gz, paired: [bidding, joint_bamcp_10000]}
      jsim: {episodes: results/ch7/seq_alpha/episodes.csv.gz, mean: "joint_bamcp@alpha=0.5", column: simulations}
      bsim: {episodes: results/ch7/seq_alpha/episodes.csv.gz, mean: "bidding@alpha=0.5", column: simulations}
      jsec: {episodes: results/ch7/seq_alpha/episodes.csv.gz, mean: "joint_bamcp@alpha=0.5", column: mean_decision_seconds}
      bsec: {episodes: results/ch7/seq_alpha/episodes.csv.gz, mean: "bidding@alpha=0.5", column: mean_decision_seconds}
      ds: {episodes: results/ch7/seed_budget/episodes.csv.gz, paired: [bidding, joint_bamcp]}
      bs: {episodes: results/ch7/seed_budget/episodes.csv.gz, mean: bidding}
      js: {episodes: results/ch7/seed_budget/episodes.csv.gz, mean: joint_bamcp}
    ours: >-
      60 paired episodes per α, 0.02 s per decision: bidding − joint {d} (at α = 0.5 bidding's two searches run
      {bsim:,.0f} simulations per decision in {bsec:.4f} s, the joint model {jsim:,.0f} in {jsec:.4f} s). The margin is 2 % of the headroom of
      searching the joint model (joint at 10⁴ − joint at 10² simulations, the same seeds: {hd[all]}), {h:.3g}; the
      control, joint at 10² against 10⁴, must fail against it: {c[all]}. Bidding also beats the joint model searched at
      10⁴ simulations ({bj[all]}). The high-α collapse: bidding at α = 1 − at α = 0.5, {hi[all]}. At the thesis's
      budgets on the compiled engine (joint BAMCP 1.5×10⁵ simulations per decision, each of the two bids 10⁵; α =
      0.5, 60 paired episodes): bidding {bs:.3f}, joint {js:.3f}, paired bidding − joint {ds[all]}
    verdict:
      findings:
        - {claim: equal, points: d, margin: h, control: c, label: "α = 0.4/0.5/0.6 (margin 2 % of the headroom)"}
        - {claim: equal, points: ds, margin: h, control: c, label: "α = 0.5 at the thesis's budgets"}
      note: "Bidding is better than the joint model wherever the thesis says they match, at 0.02 s and at the thesis's budgets, so the equality is contradicted; whether 1.5×10⁵ simulations is convergence for the joint search is not established"

  - id: ch7_fixed
    chapter: "7"
    thesis: "bidding beats Dahiya et al. on fixed-path navigation (−132 vs −200 per robot)"
    command: >-
      python eval/evaluate.py experiment=ch7_nav_fixed_wide eval.episodes=2 planner.budget=8000
      'experiment.sweep={domain.factory.map_seed:[0,1,...,99]}' eval.interleave=true hydra.run.dir=RUN && python
      benchmarks/chapters/ch7_pooled.py RUN (and ch7_nav_fixed_hard, ch7_nav_fixed; results/ch7/nav_fixed_wide_8000/README.md)
    values:
      r:
        concat:
          - {episodes: results/ch7/nav_fixed_8000/episodes.csv.gz, paired: [bidding, dahiya_whittle], x: nav_fixed, scale: 0.25}
          - {episodes: results/ch7/nav_fixed_hard_8000/episodes.csv.gz, paired: [bidding, dahiya_whittle], x: nav_fixed_hard, scale: 0.25}
          - {episodes: results/ch7/nav_fixed_wide_8000/episodes.csv.gz, paired: [bidding, dahiya_whittle], x: nav_fixed_wide, scale: 0.25}
      wb: {episodes: results/ch7/nav_fixed_wide_8000/episodes.csv.gz, mean: bidding, scale: 0.25}
      wd: {episodes: results/ch7/nav_fixed_wide_8000/episodes.csv.gz, mean: dahiya_whittle, scale: 0.25}
      sb: {json: results/ch7/thesis_fixed_path.json, key: seed_bidding}
      sd: {json: results/ch7/thesis_fixed_path.json, key: seed_dahiya}
      sg: {json: results/ch7/thesis_fixed_path.json, key: seed_gap}
      nb: {json: results/ch7/seed_budget_nav/pooled.json, list: pooled, where: {planner: bidding}, field: mean}
      nd: {json: results/ch7/seed_budget_nav/pooled.json, list: pooled, where: {planner: dahiya_whittle}, field: mean}
      ns: {json: results/ch7/seed_budget_nav/pooled.json, key: points}
    ours: >-
      paired bidding − Dahiya per robot in three human-range regimes (the thesis gives none): near the prior mean
      (`nav_fixed`) {r[nav_fixed]}; human in [0.3, 1], weak robots (`_hard`) {r[nav_fixed_hard]}; human in [0.1, 1],
      weak robots (`_wide`) {r[nav_fixed_wide]}, bidding {wb:.1f} vs Dahiya {wd:.1f}. The gap appears only after V_i
      was changed (a stuck robot's rescue valued at the posterior mean) and in the third regime tried; it is
      {r[nav_fixed_wide].mean:.0f} per robot against the thesis's {sg:.0f}, and bidding scores {wb:.0f} against the
      thesis's {sb:.0f}. Wide regime with each bid searched at ≥ 10⁵ simulations (compiled; 0.02 s per decision
      before), 30 of maps 0–99 × 1 episode: bidding {nb:.1f} vs Dahiya {nd:.1f}, paired {ns[4]} per robot
    verdict:
      findings:
        - {claim: better, points: r, label: "regimes"}
        - {claim: better, points: ns, label: "wide, 10⁵ sims per bid"}

  - id: ch7_grid
    chapter: "7"
    thesis: "bidding beats Dahiya on the general grid for every k = 2…8"
    command: >-
      python eval/evaluate.py experiment=ch7_nav_general_wide eval.episodes=2 planner.budget=8000
      'experiment.sweep={domain.factory.num_robots:[2,3,4,5,6,7,8],domain.factory.map_seed:[0,...,14]}'
      eval.interleave=true hydra.run.dir=RUN (maps 15–29 likewise, the two episodes files concatenated;
      results/ch7/nav_grid_wide_8000/README.md) && python benchmarks/chapters/ch7_pooled.py RUN
    values:
      w:
        concat:
          - {episodes: results/ch7/nav_grid_wide_8000/episodes.csv.gz, paired: ["bidding@num_robots=2", "dahiya_whittle@num_robots=2"], x: "2", scale: 0.5}
          - {episodes: results/ch7/nav_grid_wide_8000/episodes.csv.gz, paired: ["bidding@num_robots=3", "dahiya_whittle@num_robots=3"], x: "3", scale: 0.3333333333333333}
          - {episodes: results/ch7/nav_grid_wide_8000/episodes.csv.gz, paired: ["bidding@num_robots=4", "dahiya_whittle@num_robots=4"], x: "4", scale: 0.25}
          - {episodes: results/ch7/nav_grid_wide_8000/episodes.csv.gz, paired: ["bidding@num_robots=5", "dahiya_whittle@num_robots=5"], x: "5", scale: 0.2}
          - {episodes: results/ch7/nav_grid_wide_8000/episodes.csv.gz, paired: ["bidding@num_robots=6", "dahiya_whittle@num_robots=6"], x: "6", scale: 0.16666666666666666}
          - {episodes: results/ch7/nav_grid_wide_8000/episodes.csv.gz, paired: ["bidding@num_robots=7", "dahiya_whittle@num_robots=7"], x: "7", scale: 0.14285714285714285}
          - {episodes: results/ch7/nav_grid_wide_8000/episodes.csv.gz, paired: ["bidding@num_robots=8", "dahiya_whittle@num_robots=8"], x: "8", scale: 0.125}
    ours: >-
      paired bidding − Dahiya per robot on the wide ranges (`nav_grid_wide`, human in [0.1, 1], weak robots), 30
      maps × 2 episodes per k, 8,000 simulations per decision for the whole system: {w:+.1f}
    verdict:
      findings:
        - {claim: better, points: w, label: "k"}
      note: >-
        Re-run by simulations with every episode kept; it replaces the earlier transcribed rows (0.02 s per decision,
        episodes not kept), whose hard-range and default-grid regimes were not re-run. The wide regime is the third
        of three human ranges tried on the fixed path (the thesis gives none), as for F12

  - id: learned_tenth
    chapter: "learned"
    thesis: "guided search at 10 % of the simulations matches pure search"
    command: >-
      python train/train.py domain=DOMAIN hydra.run.dir=TRAIN && python eval/evaluate.py experiment=guided_vs_pure
      domain=DOMAIN checkpoint=TRAIN/checkpoint.pt 'planner.budget=[100]' 'baselines.pomcp.budget=[100,1000]'
      eval.episodes=500 eval.interleave=true hydra.run.dir=RUN (Tiger, seq_2x3: results/learned/tenth/README.md);
      UAV-h12: the command of results/ch4/regret_uav_h12/README.md
    values:
      d:
        concat:
          - {episodes: results/learned/tenth/tiger/episodes.csv.gz, paired: ["pomcp_guided@budget=100", "pomcp@budget=1000"], x: Tiger}
          - {episodes: results/learned/tenth/seq_2x3/episodes.csv.gz, paired: ["pomcp_guided@budget=100", "pomcp@budget=1000"], x: seq_2x3}
          - {episodes: results/ch4/regret_uav_h12/episodes.csv.gz, paired: ["pomcp_guided@budget=100", "pomcp@budget=1000"], x: UAV-h12}
      c:
        concat:
          - {episodes: results/learned/tenth/tiger/episodes.csv.gz, paired: ["pomcp@budget=100", "pomcp@budget=1000"], x: Tiger}
          - {episodes: results/learned/tenth/seq_2x3/episodes.csv.gz, paired: ["pomcp@budget=100", "pomcp@budget=1000"], x: seq_2x3}
          - {episodes: results/ch4/regret_uav_h12/episodes.csv.gz, paired: ["pomcp@budget=100", "pomcp@budget=1000"], x: UAV-h12}
      mt: {episodes: results/learned/tenth/tiger/episodes.csv.gz, headroom: ["pomcp@budget=1000", "pomcp@budget=100"], share: 0.02}
      ms: {episodes: results/learned/tenth/seq_2x3/episodes.csv.gz, headroom: ["pomcp@budget=1000", "pomcp@budget=100"], share: 0.02}
      mu: {episodes: results/ch4/regret_uav_h12/episodes.csv.gz, headroom: ["pomcp@budget=1000", "pomcp@budget=100"], share: 0.02}
      g:
        concat:
          - {episodes: results/learned/tenth/tiger/episodes.csv.gz, paired: ["pomcp_guided@budget=100", "net_greedy"], x: Tiger}
          - {episodes: results/learned/tenth/seq_2x3/episodes.csv.gz, paired: ["pomcp_guided@budget=100", "net_greedy"], x: seq_2x3}
          - {episodes: results/ch4/regret_uav_h12/episodes.csv.gz, paired: ["pomcp_guided@budget=100", "net_greedy"], x: UAV-h12}
    ours: >-
      paired guided − pure, 100 vs 1000 simulations, 500 worlds per domain with every episode kept: {d:+.3g}. The
      margin is 2 % of the headroom (pure at 1000 − pure at 100 on the same worlds): Tiger {mt:.3g}, seq_2x3 {ms:.3g},
      UAV-h12 {mu:.3g}; the control, pure at 100 − pure at 1000, must fail against it: {c:+.3g}. Guided search at 100
      against the net's policy head alone: {g:+.3g}
    verdict:
      findings:
        - claim: equal
          points: d
          margins: {Tiger: mt, seq_2x3: ms, UAV-h12: mu}
          control: c
          label: "TOST (margin 2 % of the headroom; control pure at 100)"
      note: >-
        On Tiger guided search is better than pure at 10× its simulations, not equal (its interval lies above the
        margin); on seq_2x3 the interval is about 30 times wider than the margin. Against the head alone, search at
        100 simulations loses a little on seq_2x3 (the interval is below 0) and is not separated on Tiger. The nets for Tiger and seq_2x3 were trained for this run (train/train.py's defaults;
        seq_2x3 with its search depth 3 and c = 0.5), one net each, committed beside the episodes; UAV-h12's is the
        policy-iteration net of docs/learned/uav_h12_policy_iteration.md. All three nets' greedy policies play the
        exact policy on every world, so these rows show the training targets (exact labels) more than search

  - id: learned_hundredth
    chapter: "learned ([docs](docs/learned/hundredth_beliefs.md))"
    thesis: "(beyond the thesis) guided search at 1/100 of the simulations is no worse than pure search by more than 2 % of the headroom, and beats it at equal wall time"
    command: >-
      bash: the eight commands of results/learned/hundredth_fresh/README.md (eval.seed 11, 12 on uav_continuous_wide; 500 paired seeds, Tag 200)
      && python -m hybridsa.experiments.hundredth_headroom; equal time: the commands of docs/learned/hundredth.md
    values:
      h:
        concat:
          - {episodes: results/learned/hundredth_fresh/uav_h12/episodes.csv.gz, paired: ["pomcp_guided@budget=100", "pomcp@budget=10000"], x: "Ch.4 uav_h12"}
          - {episodes: results/learned/hundredth_fresh/tag/episodes.csv.gz, paired: ["pomcp_guided@budget=100", "pomcp@budget=10000"], x: "Tag"}
          - {episodes: results/learned/hundredth_fresh/sa_simplex/episodes.csv.gz, paired: ["pomcp_guided@budget=100", "pomcp_100x@budget=10000"], x: "Ch.5 sa_simplex"}
          - {episodes: results/learned/hundredth_fresh/seq_3x10/episodes.csv.gz, paired: ["net_lookahead", "pomcp_100x@budget=10000"], x: "Ch.7 seq_3x10 (lookahead)"}
          - {episodes: results/learned/hundredth_fresh/uav_continuous/episodes.csv.gz, paired: ["pomcp_guided@budget=100", "pomcp_100x@budget=10000"], x: "Ch.6 uav_continuous"}
          - {episodes: results/learned/hundredth_fresh/uav_continuous_wide/episodes.csv.gz, paired: ["pomcp_guided@budget=100", "pomcp_100x@budget=10000"], x: "Ch.6 uav_continuous_wide"}
          - {episodes: results/learned/hundredth_fresh/uav_continuous_wide6/episodes.csv.gz, paired: ["pomcp_guided@budget=100", "pomcp_100x@budget=10000"], x: "Ch.6 uav_continuous_wide6"}
          - {episodes: results/learned/hundredth_fresh/uav_continuous_ba/episodes.csv.gz, paired: ["pomcp_guided@budget=100", "pomcp_100x@budget=10000"], x: "Ch.6 uav_continuous_ba"}
      c:
        concat:
          - {episodes: results/learned/hundredth_fresh/uav_h12/episodes.csv.gz, paired: ["pomcp_same@budget=100", "pomcp@budget=10000"], x: "Ch.4 uav_h12"}
          - {episodes: results/learned/hundredth_fresh/tag/episodes.csv.gz, paired: ["pomcp_same@budget=100", "pomcp@budget=10000"], x: "Tag"}
          - {episodes: results/learned/hundredth_fresh/sa_simplex/episodes.csv.gz, paired: ["pomcp_same@budget=100", "pomcp_100x@budget=10000"], x: "Ch.5 sa_simplex"}
          - {episodes: results/learned/hundredth_fresh/seq_3x10/episodes.csv.gz, paired: ["pomcp_same@budget=100", "pomcp_100x@budget=10000"], x: "Ch.7 seq_3x10 (lookahead)"}
          - {episodes: results/learned/hundredth_fresh/uav_continuous/episodes.csv.gz, paired: ["pomcp_same@budget=100", "pomcp_100x@budget=10000"], x: "Ch.6 uav_continuous"}
          - {episodes: results/learned/hundredth_fresh/uav_continuous_wide/episodes.csv.gz, paired: ["pomcp_same@budget=100", "pomcp_100x@budget=10000"], x: "Ch.6 uav_continuous_wide"}
          - {episodes: results/learned/hundredth_fresh/uav_continuous_wide6/episodes.csv.gz, paired: ["pomcp_same@budget=100", "pomcp_100x@budget=10000"], x: "Ch.6 uav_continuous_wide6"}
          - {episodes: results/learned/hundredth_fresh/uav_continuous_ba/episodes.csv.gz, paired: ["pomcp_same@budget=100", "pomcp_100x@budget=10000"], x: "Ch.6 uav_continuous_ba"}
      m0: {episodes: results/learned/hundredth_fresh/uav_h12/episodes.csv.gz, headroom: ["pomcp@budget=10000", "pomcp_same@budget=100"], share: 0.02}
      m1: {episodes: results/learned/hundredth_fresh/tag/episodes.csv.gz, headroom: ["pomcp@budget=10000", "pomcp_same@budget=100"], share: 0.02}
      m2: {episodes: results/learned/hundredth_fresh/sa_simplex/episodes.csv.gz, headroom: ["pomcp_100x@budget=10000", "pomcp_same@budget=100"], share: 0.02}
      m3: {episodes: results/learned/hundredth_fresh/seq_3x10/episodes.csv.gz, headroom: ["pomcp_100x@budget=10000", "pomcp_same@budget=100"], share: 0.02}
      m4: {episodes: results/learned/hundredth_fresh/uav_continuous/episodes.csv.gz, headroom: ["pomcp_100x@budget=10000", "pomcp_same@budget=100"], share: 0.02}
      m5: {episodes: results/learned/hundredth_fresh/uav_continuous_wide/episodes.csv.gz, headroom: ["pomcp_100x@budget=10000", "pomcp_same@budget=100"], share: 0.02}
      m6: {episodes: results/learned/hundredth_fresh/uav_continuous_wide6/episodes.csv.gz, headroom: ["pomcp_100x@budget=10000", "pomcp_same@budget=100"], share: 0.02}
      m7: {episodes: results/learned/hundredth_fresh/uav_continuous_ba/episodes.csv.gz, headroom: ["pomcp_100x@budget=10000", "pomcp_same@budget=100"], share: 0.02}
      e:
        concat:
          - {episodes: results/learned/hundredth_fresh/uav_h12/episodes_time.csv.gz, paired: ["pomcp_guided@budget=0.01", "pomcp@budget=0.01"], x: "Ch.4 uav_h12"}
          - {episodes: results/learned/hundredth_fresh/tag/episodes_time.csv.gz, paired: ["pomcp_guided@budget=0.01", "pomcp@budget=0.01"], x: "Tag"}
          - {episodes: results/learned/hundredth_fresh/sa_simplex/episodes_time.csv.gz, paired: ["pomcp_guided_time@budget=0.01", "pomcp_time@budget=0.01"], x: "Ch.5 sa_simplex"}
          - {episodes: results/learned/hundredth_fresh/seq_3x10/episodes_time.csv.gz, paired: ["net_lookahead", "pomcp_time@budget=0.01"], x: "Ch.7 seq_3x10 (lookahead)"}
          - {episodes: results/learned/hundredth_fresh/uav_continuous/episodes_time.csv.gz, paired: ["pomcp_guided_time@budget=0.01", "pomcp_time@budget=0.01"], x: "Ch.6 uav_continuous"}
          - {episodes: results/learned/hundredth_fresh/uav_continuous_wide/episodes_time.csv.gz, paired: ["pomcp_guided_time@budget=0.01", "pomcp_time@budget=0.01"], x: "Ch.6 uav_continuous_wide"}
          - {episodes: results/learned/hundredth_fresh/uav_continuous_wide6/episodes_time.csv.gz, paired: ["pomcp_guided_time@budget=0.01", "pomcp_time@budget=0.01"], x: "Ch.6 uav_continuous_wide6"}
          - {episodes: results/learned/hundredth_fresh/uav_continuous_ba/episodes_time.csv.gz, paired: ["pomcp_guided_time@budget=0.01", "pomcp_time@budget=0.01"], x: "Ch.6 uav_continuous_ba"}
    ours: >-
      Re-run on fresh seeds (none of them seen when the variants were chosen), three arms per domain on the same seeds:
      guided at 100 simulations (Ch.7: the net's exact one-step lookahead), pure POMCP at 100 and at 10⁴; 500 paired
      runs (Tag 200). Guided − pure at 10⁴: {h:+.3g}. The margin is 2 % of the headroom (pure at 10⁴ − pure at 100 on
      the same seeds), and the control, pure at 100 − pure at 10⁴, must fail against it: {c:+.3g}. Every number per
      domain: results/learned/hundredth_fresh/table.md. At equal wall time, guided (Ch.7: the lookahead) and pure at
      the same 0.01 s per decision on the same fresh seeds, every episode kept (episodes_time.csv.gz): {e:+.3g}
    verdict:
      findings:
        - claim: noninferior
          points: h
          control: c
          margins: {"Ch.4 uav_h12": m0, "Tag": m1, "Ch.5 sa_simplex": m2, "Ch.7 seq_3x10 (lookahead)": m3, "Ch.6 uav_continuous": m4, "Ch.6 uav_continuous_wide": m5, "Ch.6 uav_continuous_wide6": m6, "Ch.6 uav_continuous_ba": m7}
          label: "no worse than 100× pure (margin 2 % of the headroom; control pure at 100)"
        - {claim: better, points: e, label: "equal wall time (0.01 s)"}
      note: "Where the control passes too, pure search at 100 already matches pure at 10⁴ within the margin and the row cannot tell. Variants tried before these runs fixed the arms (results/learned/hundredth/*_summary.json): sa_simplex 3 (two priors, a second net), seq_3x10 at least 5 (three nets, two priors, then the exact lookahead), uav_continuous_ba 2 nets, every other domain 1; the fresh seeds judge the last choice once"

  - id: learned_time
    chapter: "learned"
    thesis: "guided beats pure at equal wall time"
    command: >-
      python eval/evaluate.py experiment=guided_vs_pure_time domain=DOMAIN checkpoint=NET 'planner.budget=[T]'
      'baselines.pomcp.budget=[T]' eval.episodes=500 eval.interleave=true hydra.run.dir=RUN (each domain's T, net and
      settings: results/learned/equal_time/README.md)
    values:
      d:
        concat:
          - {episodes: results/learned/equal_time/tiger/episodes.csv.gz, paired: ["pomcp_guided@budget=0.001", "pomcp@budget=0.001"], x: "Tiger at 1 ms"}
          - {episodes: results/learned/equal_time/seq_2x3/episodes.csv.gz, paired: ["pomcp_guided@budget=0.01", "pomcp@budget=0.01"], x: "seq_2x3 at 10 ms"}
          - {episodes: results/learned/equal_time/uav_h12/episodes.csv.gz, paired: ["pomcp_guided@budget=0.002", "pomcp@budget=0.002"], x: "UAV-h12 at 2 ms"}
          - {episodes: results/learned/equal_time/uav_h12/episodes.csv.gz, paired: ["pomcp_guided@budget=0.005", "pomcp@budget=0.005"], x: "UAV-h12 at 5 ms"}
    ours: "paired guided − pure at the same seconds per decision, 500 worlds per domain with every episode kept: {d:+.3g}"
    verdict:
      findings:
        - {claim: better, points: d, label: "domains"}
      note: >-
        Seconds budgets on the shared 2-core machine at a load of about 2 (one process per core;
        results/learned/equal_time/README.md). The nets' greedy policies play the exact policy on every world, so the guided rows
        largely show their training targets; the transcribed points this row read before (some without n) are
        replaced
