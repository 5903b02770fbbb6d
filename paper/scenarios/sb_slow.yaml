# scout_best with a slower preferred cruise speed (assumed v_opt 20 -> 10 px/step): at 10 px/step a UAV
# turning at pi/6 rad/step clears an obstacle in a third of the distance it needs at 30, and episodes give
# more transitions to learn from.
env:
  obstacle_order: nearest
  observation_frame: heading
  obstacle_gap_scale: 100
  reward: {distance_coef: 15, progress_coef: 60, formation_coef: 0, motion_reward: displacement, v_opt: 10}
sac: {reward_assignment: per_agent}
exploration: {noise_placement: before_tanh}
