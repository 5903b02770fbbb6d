# Each agent's TD target gets its own reward r_i (Algorithm 1 writes r_i), not the team sum.
sac: {reward_assignment: per_agent}
