# Departure: potential-based proximity shaping (the paper's reward has no such term), c = 5, d0 = 60 px, with
# gamma = sac.gamma (0.98): F = gamma Phi(s') - Phi(s), which keeps the optimal policy (Ng, Harada & Russell 1999).
extends: ../bases/competent
env: {reward: {proximity_coef: 5, proximity_distance: 60}}
departures:
  env.reward.proximity_coef: "a graded warning before a collision, where the paper's reward gives only the -150 at it"
