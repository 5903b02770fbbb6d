# own_gradient with five times the paper's training budget (1500 episodes): how far more episodes take it.
extends: ../bases/competent
sac: {actor_gradient: own, episodes: 1500}
departures:
  sac.episodes: "five times the paper's budget: where the learning curve goes beyond 300 episodes"
