# own_push_back with a collision penalty four times the paper's (600 instead of 150): the diagnostics of
# own_push_back show its UAVs buying progress with collisions; here a collision costs what 40 px of progress earns.
extends: ../bases/competent
sac: {actor_gradient: own}
env: {on_collision: push_back, reward: {collision_penalty: 600}}
departures:
  env.on_collision: "longer episodes give the critic many more samples, near-misses among them"
  env.reward.collision_penalty: "with crash-tolerant episodes a collision must cost more than the progress it buys"
