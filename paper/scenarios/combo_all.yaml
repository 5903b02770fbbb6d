# combo_shaping plus the motion rewards on displacement and lethal walls (no wall-riding).
env: {obstacle_order: nearest, lethal_walls: true, reward: {distance_coef: 15, progress_coef: 60, motion_reward: displacement}}
exploration: {noise_placement: before_tanh}
