# scout_best with a stronger progress reward (assumed progress_coef 60 -> 150 per v_max closed): the shaped
# reward then outweighs the fixed entropy bonus (alpha 0.2, paper) by more.
env:
  obstacle_order: nearest
  observation_frame: heading
  obstacle_gap_scale: 100
  reward: {distance_coef: 15, progress_coef: 150, formation_coef: 0, motion_reward: displacement}
sac: {reward_assignment: per_agent}
exploration: {noise_placement: before_tanh}
