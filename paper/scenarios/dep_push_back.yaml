# Departure: crash-tolerant training episodes (the paper ends the episode at the first collision): a UAV that
# collides takes the -150 and returns to where it was; the episode goes on to success or timeout. Episodes run
# up to 300 steps, so a run costs several times a competent one.
extends: ../bases/competent
env: {on_collision: push_back}
departures:
  env.on_collision: "longer episodes give the critic many more samples, near-misses among them"
