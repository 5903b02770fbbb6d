# Departure: 3-step TD targets (the paper's Algorithm 1 bootstraps after one step). The reward of reaching the
# target or colliding reaches the critic's estimate of the states three steps earlier in one update.
extends: ../bases/competent
sac: {n_step: 3}
departures:
  sac.n_step: "3-step returns carry the completion and collision rewards back faster than one-step TD"
