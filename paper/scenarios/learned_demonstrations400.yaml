# The learned regime's values with twice the demonstrations (400 scripted episodes instead of 200): toward the
# 90% stretch target of the departures issue (paper/REPLICATION.md, "Where SAC learns the task").
sac: {actor_gradient: own, demonstration_bc: 10}
train: {demonstrations: 400}
departures:
  train.demonstrations: "successful, collision-free transitions in the replay from the start, which 300 episodes of exploration rarely find"
  sac.demonstration_bc: "the critic alone does not teach the actor to leave the straight line; the demonstrated actions do"
