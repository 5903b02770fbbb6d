# scout_best with a stronger progress reward (assumed progress_coef 60 -> 150 per v_max closed): the shaped
# reward then outweighs the fixed entropy bonus (alpha 0.2, paper) by more.
extends: ../bases/competent
env:
  reward: {progress_coef: 150}
