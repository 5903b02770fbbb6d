# scout_best with a larger mission bonus (assumed task_completion_bonus 50 -> 500): finishing now pays far
# more than staying alive, the imbalance the diagnostics found (finishing paid about what living did).
env:
  obstacle_order: nearest
  observation_frame: heading
  obstacle_gap_scale: 100
  reward: {distance_coef: 15, progress_coef: 60, formation_coef: 0, motion_reward: displacement, task_completion_bonus: 500}
sac: {reward_assignment: per_agent}
exploration: {noise_placement: before_tanh}
