# The regime critic_taught_utd4 as the team grows (issue 44): its configuration
# (paper/scenarios/ct_mirror_terminal25_window1_without_gap_utd4.yaml, given first) at N = 3 and at N = 8 UAVs
# (paper/scenarios/ct_utd4_team8.yaml, departing on env.n_uavs only), both critics x 3 seeds:
#   snakemake -j2 --configfile paper/scenarios/ct_mirror_terminal25_window1_without_gap_utd4.yaml paper/critic_taught_utd4_scaling.yaml
# The N = 3 runs are seeds 0-2 of paper/critic_taught_utd4.yaml (shared, results/runs/<hash>/). Outputs beside the
# other team-size studies: figures/scaling/critic_taught_utd4/ (N = 3), figures/scaling/critic_taught_utd4/
# ct_utd4_team8/, and the claims at each N as the columns of figures/scaling/critic_taught_utd4/verdicts.md.
results: results/critic_taught_utd4_scaling
figures: figures/scaling/critic_taught_utd4
seeds: [0, 1, 2]
record: {seeds: [0]}
regimes:
  - {name: n3_3_seeds, figures: figures/scaling/critic_taught_utd4}
  - {name: n8_3_seeds, figures: figures/scaling/critic_taught_utd4/ct_utd4_team8}
study: team_size
scenarios: [ct_utd4_team8]
