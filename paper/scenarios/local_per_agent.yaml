# local_shaping with each agent's own reward r_i in its TD target.
env: {obstacle_order: nearest, observation_frame: heading, obstacle_gap_scale: 100, reward: {distance_coef: 15, progress_coef: 60}}
sac: {reward_assignment: per_agent}
exploration: {noise_placement: before_tanh}
