# scout_best with obstacle gaps over 200 px instead of 100 (assumed obstacle_gap_scale): an obstacle shows in
# the observation from twice as far, so a UAV at 30 px/step sees it about 6 steps ahead rather than 3.
env:
  obstacle_order: nearest
  observation_frame: heading
  obstacle_gap_scale: 200
  reward: {distance_coef: 15, progress_coef: 60, formation_coef: 0, motion_reward: displacement}
sac: {reward_assignment: per_agent}
exploration: {noise_placement: before_tanh}
