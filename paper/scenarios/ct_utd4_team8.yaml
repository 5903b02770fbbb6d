# The regime critic_taught_utd4 (ct_mirror_terminal25_window1_without_gap_utd4: four critic steps per actor step
# beside the crash-window branches) at eight UAVs instead of the paper's three, departing on env.n_uavs only
# (issue 44; paper/critic_taught_utd4_scaling.yaml).
extends: ct_mirror_terminal25_window1_without_gap_utd4
env: {n_uavs: 8}
departures:
  env.n_uavs: "the team-size study: does the attention critic's advantage appear as the team grows?"
