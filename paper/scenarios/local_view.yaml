# What a UAV needs to avoid obstacles, in the form a small network reads easily: obstacles nearest first,
# every offset in the UAV's own heading frame, and obstacle gaps over 100 px (capped at 1).
env: {obstacle_order: nearest, observation_frame: heading, obstacle_gap_scale: 100}
