# The learned regime (over competent) with the cloning weight falling linearly from 10 to 0 by episode 150.
extends: ../bases/competent
sac: {actor_gradient: own, demonstration_bc: 10, demonstration_bc_until: 150}
train: {demonstrations: 400}
departures:
  train.demonstrations: "successful, collision-free transitions in the replay from the start, which 300 episodes of exploration rarely find"
  sac.demonstration_bc: "the critic alone does not teach the actor to leave the straight line; the demonstrated actions do"
  sac.demonstration_bc_until: "after the demonstrations have shown the way, the final policy is SAC's own"
