# own_gradient with a collision penalty four times the paper's (600 instead of 150), episodes still ending at the
# first collision: with the competent progress reward a crash near the target keeps most of what the flight earned,
# so the critic sees little difference between the straight line and a detour; a dearer crash widens it.
extends: ../bases/competent
sac: {actor_gradient: own}
env: {reward: {collision_penalty: 600}}
departures:
  env.reward.collision_penalty: "a crash must cost more than the progress a straight line through an obstacle buys"
