# scout_best with a weaker progress reward (assumed progress_coef 60 -> 20): progress pays out on the way, so
# a UAV that crashes near the target keeps most of it; a weaker one makes the crash cost relatively more.
extends: ../bases/competent
env:
  reward: {progress_coef: 20}
