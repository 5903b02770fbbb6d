# scout_best with a five times stronger boundary penalty (assumed boundary_coef 2 -> 10): the competent
# policies still ride the top wall in some episodes (Fig. 1 of figures/competent/).
env:
  obstacle_order: nearest
  observation_frame: heading
  obstacle_gap_scale: 100
  reward: {distance_coef: 15, progress_coef: 60, formation_coef: 0, motion_reward: displacement, boundary_coef: 10}
sac: {reward_assignment: per_agent}
exploration: {noise_placement: before_tanh}
