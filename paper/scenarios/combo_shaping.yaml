# What helped alone, together: nearest-first obstacles, noise before the tanh, the stronger distance penalty
# and a stronger progress reward (assumed coefficient: 60 per v_max of distance closed).
env: {obstacle_order: nearest, reward: {distance_coef: 15, progress_coef: 60}}
exploration: {noise_placement: before_tanh}
