# The critic-taught regime as the team grows (issue 28): its configuration (paper/scenarios/
# ct_bc_hold150_until200_cql1.yaml, given first) at N = 3 and at N = 8 UAVs (paper/scenarios/ct_taught_team8.yaml,
# departing on env.n_uavs only), both critics x 3 seeds, the paper's 300 episodes:
#   snakemake -j2 --configfile paper/scenarios/ct_bc_hold150_until200_cql1.yaml paper/critic_taught_scaling.yaml
# The N = 3 runs are the critic-taught regime's seeds 0-2 (shared, results/runs/<hash>/). Outputs beside the
# competent team-size study: figures/scaling/critic_taught/ (N = 3), figures/scaling/critic_taught/ct_taught_team8/,
# and the study's summary and the claims at each N as the columns of figures/scaling/critic_taught/verdicts.md.
results: results/critic_taught_scaling
figures: figures/scaling/critic_taught
seeds: [0, 1, 2]
record: {seeds: [0]}
regimes:
  - {name: n3_3_seeds, figures: figures/scaling/critic_taught}
  - {name: n8_3_seeds, figures: figures/scaling/critic_taught/ct_taught_team8}
study: team_size
scenarios: [ct_taught_team8]
