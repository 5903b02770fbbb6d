# The learned regime's values with half the demonstrations (200 scripted episodes instead of 400): the regime as
# it first passed 80% (paper/REPLICATION.md, "Where SAC learns the task").
extends: ../bases/competent
sac: {actor_gradient: own, demonstration_bc: 10}
train: {demonstrations: 200}
departures:
  train.demonstrations: "successful, collision-free transitions in the replay from the start, which 300 episodes of exploration rarely find"
  sac.demonstration_bc: "the critic alone does not teach the actor to leave the straight line; the demonstrated actions do"
