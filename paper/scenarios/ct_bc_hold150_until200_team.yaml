# The held schedule (ct_bc_hold150_until200) with every agent's TD target on the team reward (config.yaml's
# assumption) instead of its own r_i: the first collision of any UAV ends the episode, so under r_i a teammate's
# crash costs an agent nothing but the steps it loses, and its critic need not tell a crash course from a detour.
extends: ct_bc_hold150_until200
sac: {reward_assignment: team}
