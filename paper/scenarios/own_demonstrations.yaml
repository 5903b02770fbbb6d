# own_gradient with the replay seeded with 200 scripted episodes (see dep_demonstrations).
extends: ../bases/competent
sac: {actor_gradient: own}
train: {demonstrations: 200}
departures:
  train.demonstrations: "successful, collision-free transitions in the replay from the start, which 300 episodes of exploration rarely find"
