# The team-size study (issue "Where attention should matter"): the claims at N = 3, 5 and 8 UAVs, both critics x
# 3 seeds, the paper's 300 episodes, in the competent configuration (it extends paper/bases/competent.yaml; the
# learned regime had not landed when this ran):
#   snakemake -j2 --configfile paper/scaling.yaml
# The main config is N = 3 (its runs are the competent regime's seeds 0-2); paper/scenarios/team5.yaml and
# team8.yaml depart from the paper on env.n_uavs only. Outputs: figures/scaling/ (N = 3), figures/scaling/NAME/,
# and the study's summary (summary.md, effect_vs_n.csv, success_vs_n.png) and the claims at every N as the
# columns of figures/scaling/verdicts.md, all in figures/scaling/.
results: results/scaling
figures: figures/scaling
seeds: [0, 1, 2]
record: {seeds: [0]}
regimes:
  - {name: n3_3_seeds, figures: figures/scaling}
  - {name: n5_3_seeds, figures: figures/scaling/team5}
  - {name: n8_3_seeds, figures: figures/scaling/team8}
study: team_size
scenarios: [team5, team8]
extends: bases/competent
