# The critic-taught regime with the critic bench's pick as the team grows (issue 44): its configuration
# (paper/scenarios/ct_bc_hold150_until200_cql1_mirror_terminal25.yaml, given first) at N = 3 and at N = 8 UAVs
# (paper/scenarios/ct_mirror_terminal25_team8.yaml, departing on env.n_uavs only), both critics x 3 seeds:
#   snakemake -j2 --configfile paper/scenarios/ct_bc_hold150_until200_cql1_mirror_terminal25.yaml paper/critic_taught_mirror_scaling.yaml
# The N = 3 runs are seeds 0-2 of paper/critic_taught_mirror.yaml (shared, results/runs/<hash>/). Outputs beside the
# critic-taught team-size study: figures/scaling/critic_taught_mirror/ (N = 3), figures/scaling/critic_taught_mirror/
# ct_mirror_terminal25_team8/, and the claims at each N as the columns of figures/scaling/critic_taught_mirror/verdicts.md.
results: results/critic_taught_mirror_scaling
figures: figures/scaling/critic_taught_mirror
seeds: [0, 1, 2]
record: {seeds: [0]}
regimes:
  - {name: n3_3_seeds, figures: figures/scaling/critic_taught_mirror}
  - {name: n8_3_seeds, figures: figures/scaling/critic_taught_mirror/ct_mirror_terminal25_team8}
study: team_size
scenarios: [ct_mirror_terminal25_team8]
