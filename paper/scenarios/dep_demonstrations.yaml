# Departure: the replay seeded with 200 episodes of the scripted controller, flown with the training's pulse and
# noise (the paper's replay starts empty). It turns the question into learning from demonstrations: read it beside
# the imitation reference (the actor's network fitted to scripted's actions alone).
extends: ../bases/competent
train: {demonstrations: 200}
departures:
  train.demonstrations: "successful, collision-free transitions in the replay from the start, which 300 episodes of exploration rarely find"
