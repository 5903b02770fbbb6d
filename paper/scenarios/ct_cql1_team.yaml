# CQL's gap with no cloning term (ct_cql1), every agent's TD target on the team reward (config.yaml's assumption)
# instead of its own r_i, so every critic pays for every UAV's crash.
extends: ct_cql1
sac: {reward_assignment: team}
