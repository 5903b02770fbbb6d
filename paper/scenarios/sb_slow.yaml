# scout_best with a slower preferred cruise speed (assumed v_opt 20 -> 10 px/step): at 10 px/step a UAV
# turning at pi/6 rad/step clears an obstacle in a third of the distance it needs at 30, and episodes give
# more transitions to learn from.
extends: ../bases/competent
env:
  reward: {v_opt: 10}
