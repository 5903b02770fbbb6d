# A standing penalty for distance to the target 15 times larger (assumed coefficient): per UAV-step up to
# -15 per world diagonal, against at most +6.5 of the paper's alignment, speed and movement terms, so that
# lingering away from the target no longer pays better than finishing.
env: {reward: {distance_coef: 15}}
