# Speed and movement rewards on the distance actually moved, not the commanded speed (a UAV pinned at a wall
# earns them for not moving otherwise).
env: {reward: {motion_reward: displacement}}
