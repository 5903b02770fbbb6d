# ct_bc_until150 (over competent) with a fixed entropy weight of 0.02 instead of the paper's 0.2.
extends: ../bases/competent
sac: {actor_gradient: own, demonstration_bc: 10, demonstration_bc_until: 150, alpha: 0.02}
train: {demonstrations: 400}
departures:
  train.demonstrations: "successful, collision-free transitions in the replay from the start, which 300 episodes of exploration rarely find"
  sac.demonstration_bc: "the critic alone does not teach the actor to leave the straight line; the demonstrated actions do"
  sac.demonstration_bc_until: "after the demonstrations have shown the way, the final policy is SAC's own"
  sac.alpha: "a ten times smaller entropy weight: the scaled reward dominates the soft target"
