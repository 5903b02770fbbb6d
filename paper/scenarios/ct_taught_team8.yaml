# The critic-taught regime (ct_bc_hold150_until200_cql1) with eight UAVs instead of the paper's three: UAV-UAV
# collisions are a third of the held-out failures at N = 8 in competent, where attention over the other UAVs
# should show if anywhere (issue 28; paper/critic_taught_scaling.yaml).
extends: ct_bc_hold150_until200_cql1
env: {n_uavs: 8}
departures:
  env.n_uavs: "the team-size study: does the attention critic's advantage appear as the team grows?"
