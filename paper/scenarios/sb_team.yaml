# scout_best with the team reward in every TD target (sac.reward_assignment back to team): per_agent alone
# hurt the literal config, so this checks whether it helps inside scout_best.
env:
  obstacle_order: nearest
  observation_frame: heading
  obstacle_gap_scale: 100
  reward: {distance_coef: 15, progress_coef: 60, formation_coef: 0, motion_reward: displacement}
exploration: {noise_placement: before_tanh}
