# The competent configuration's values, its one home (paper/scenarios/competent.yaml, the studies built on it and
# the screening's variations of it name it as `extends: ../bases/competent` or `extends: bases/competent`). The
# screening's best combination on the Intel host (scout_best), on its plateau under the numeric profile
# (figures/screening/summary.md). Only assumed values move
# (paper/ASSUMPTIONS.md): the observation in the UAV's heading frame, obstacles nearest first with gaps over
# 100 px; speed and movement rewards on the distance moved; a distance penalty of 15 and a progress reward of 60;
# no formation term; each agent's own reward r_i in its TD target; the exploration noise before the tanh.
env:
  obstacle_order: nearest
  observation_frame: heading
  obstacle_gap_scale: 100
  reward: {distance_coef: 15, progress_coef: 60, formation_coef: 0, motion_reward: displacement}
sac: {reward_assignment: per_agent}
exploration: {noise_placement: before_tanh}
