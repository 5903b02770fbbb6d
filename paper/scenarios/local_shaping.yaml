# local_view plus combo_shaping's reward and exploration changes (distance penalty 15, progress 60, noise
# before the tanh).
env: {obstacle_order: nearest, observation_frame: heading, obstacle_gap_scale: 100, reward: {distance_coef: 15, progress_coef: 60}}
exploration: {noise_placement: before_tanh}
