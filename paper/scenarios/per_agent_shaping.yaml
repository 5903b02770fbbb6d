# Each agent learns from its own reward r_i, and lingering no longer pays: per_agent with combo_shaping's
# reward and exploration changes (distance penalty 15, progress 60, nearest-first obstacles, noise before tanh).
# Alone, per_agent makes hovering the best policy (its per-step shaping outweighs the +200 of finishing).
env: {obstacle_order: nearest, reward: {distance_coef: 15, progress_coef: 60}}
sac: {reward_assignment: per_agent}
exploration: {noise_placement: before_tanh}
