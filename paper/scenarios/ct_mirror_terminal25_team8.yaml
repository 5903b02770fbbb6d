# The critic-taught regime with the critic bench's pick (ct_bc_hold150_until200_cql1_mirror_terminal25) at eight
# UAVs instead of the paper's three, departing on env.n_uavs only (issue 44; paper/critic_taught_mirror_scaling.yaml).
extends: ct_bc_hold150_until200_cql1_mirror_terminal25
env: {n_uavs: 8}
departures:
  env.n_uavs: "the team-size study: does the attention critic's advantage appear as the team grows?"
