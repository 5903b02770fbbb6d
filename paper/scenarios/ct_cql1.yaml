# Over competent: 400 scripted episodes in the replay, CQL's conservative gap (weight 1) on the demonstrated states
# in the critic loss, the own actor gradient, and no cloning term at any episode: what the demonstrations show
# reaches the actor only through the critic.
extends: ../bases/competent
sac: {actor_gradient: own, demonstration_conservative: 1}
train: {demonstrations: 400}
departures:
  train.demonstrations: "successful, collision-free transitions in the replay from the start, which 300 episodes of exploration rarely find"
  sac.demonstration_conservative: "the critic rates the demonstrated actions above the policy's own, so it, not a cloning term, teaches them"
