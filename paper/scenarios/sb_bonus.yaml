# scout_best with a larger mission bonus (assumed task_completion_bonus 50 -> 500): finishing now pays far
# more than staying alive, the imbalance the diagnostics found (finishing paid about what living did).
extends: ../bases/competent
env:
  reward: {task_completion_bonus: 500}
