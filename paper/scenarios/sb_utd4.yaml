# scout_best with 4 critic and 4 actor updates per env step (assumed K_critic = K_actor = 4): a run of 300
# episodes holds only about 6000 env steps, so each transition is learnt from 4 times as often.
env:
  obstacle_order: nearest
  observation_frame: heading
  obstacle_gap_scale: 100
  reward: {distance_coef: 15, progress_coef: 60, formation_coef: 0, motion_reward: displacement}
sac: {reward_assignment: per_agent, critic_updates: 4, actor_updates: 4}
exploration: {noise_placement: before_tanh}
