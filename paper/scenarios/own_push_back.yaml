# own_gradient with crash-tolerant training episodes: many more samples per episode, near-misses among them.
extends: ../bases/competent
sac: {actor_gradient: own}
env: {on_collision: push_back}
departures:
  env.on_collision: "longer episodes give the critic many more samples, near-misses among them"
