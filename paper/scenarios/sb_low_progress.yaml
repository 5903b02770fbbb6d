# scout_best with a weaker progress reward (assumed progress_coef 60 -> 20): progress pays out on the way, so
# a UAV that crashes near the target keeps most of it; a weaker one makes the crash cost relatively more.
env:
  obstacle_order: nearest
  observation_frame: heading
  obstacle_gap_scale: 100
  reward: {distance_coef: 15, progress_coef: 20, formation_coef: 0, motion_reward: displacement}
sac: {reward_assignment: per_agent}
exploration: {noise_placement: before_tanh}
