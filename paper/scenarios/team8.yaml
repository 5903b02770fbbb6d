# Eight UAVs instead of the paper's three (the team-size study, paper/scaling.yaml): each UAV's critic input and
# attention now span seven others.
extends: ../bases/competent
env: {n_uavs: 8}
departures:
  env.n_uavs: "the team-size study: does the attention critic's advantage appear as the team grows?"
