# scout_best with an update round every second env step (assumed T_min 1 -> 2): half the updates per
# transition, the other side of sb_utd4, whose training success rose and then fell back.
env:
  obstacle_order: nearest
  observation_frame: heading
  obstacle_gap_scale: 100
  reward: {distance_coef: 15, progress_coef: 60, formation_coef: 0, motion_reward: displacement}
sac: {reward_assignment: per_agent, update_every: 2}
exploration: {noise_placement: before_tanh}
