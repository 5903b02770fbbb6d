# The learned regime (over competent) with the actor's Q term off: the control of what its critic teaches.
extends: ../bases/competent
sac: {actor_gradient: own, demonstration_bc: 10, critic_free_actor: true}
train: {demonstrations: 400}
departures:
  train.demonstrations: "successful, collision-free transitions in the replay from the start, which 300 episodes of exploration rarely find"
  sac.demonstration_bc: "the critic alone does not teach the actor to leave the straight line; the demonstrated actions do"
