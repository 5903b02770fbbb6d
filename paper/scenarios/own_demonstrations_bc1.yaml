# own_demonstrations with a behaviour-cloning term of weight 1 in the actor loss: MSE between the policy's mode
# and the scripted controller's clean actions on the 200 demonstration episodes (SAC from demonstrations).
extends: ../bases/competent
sac: {actor_gradient: own, demonstration_bc: 1}
train: {demonstrations: 200}
departures:
  train.demonstrations: "successful, collision-free transitions in the replay from the start, which 300 episodes of exploration rarely find"
  sac.demonstration_bc: "the critic alone does not teach the actor to leave the straight line; the demonstrated actions do"
