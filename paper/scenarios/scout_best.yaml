# The best combination of a first one-seed exploration (2 seeds: 0.37, 0.33 held-out success): the observation
# in the UAV's frame with nearest-first obstacles and gaps over 100 px, motion rewards on displacement, a
# stronger distance penalty (15) and progress reward (60), no formation term, each agent's own reward r_i,
# and noise before the tanh.
env:
  obstacle_order: nearest
  observation_frame: heading
  obstacle_gap_scale: 100
  reward: {distance_coef: 15, progress_coef: 60, formation_coef: 0, motion_reward: displacement}
sac: {reward_assignment: per_agent}
exploration: {noise_placement: before_tanh}
# Budget: the best scenario of the screening is also run with the attention critic.
variants: [attention, baseline]
