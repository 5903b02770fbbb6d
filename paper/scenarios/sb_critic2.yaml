# scout_best with two critic updates per actor update (assumed K_critic 1 -> 2): the critic, which has to
# learn where crashes come from, gets twice the steps, the actor keeps its pace (sb_utd4 sped both up and
# then fell back).
env:
  obstacle_order: nearest
  observation_frame: heading
  obstacle_gap_scale: 100
  reward: {distance_coef: 15, progress_coef: 60, formation_coef: 0, motion_reward: displacement}
sac: {reward_assignment: per_agent, critic_updates: 2}
exploration: {noise_placement: before_tanh}
