# Four critic and four actor updates per env step (K_critic = K_actor = 4 in Algorithm 1).
sac: {critic_updates: 4, actor_updates: 4}
seeds: [0]                           # budget: one seed (about 4x the compute of a run)
record: {seeds: [0]}
