# ct_bc_until150 (over competent) with four critic steps per env step with LayerNorm critics (RLPD's high update ratio).
extends: ../bases/competent
sac: {actor_gradient: own, demonstration_bc: 10, demonstration_bc_until: 150, critic_updates: 4, critic_layer_norm: true}
train: {demonstrations: 400}
departures:
  train.demonstrations: "successful, collision-free transitions in the replay from the start, which 300 episodes of exploration rarely find"
  sac.demonstration_bc: "the critic alone does not teach the actor to leave the straight line; the demonstrated actions do"
  sac.demonstration_bc_until: "after the demonstrations have shown the way, the final policy is SAC's own"
  sac.critic_layer_norm: "normalised critics make more critic steps per sample worth trying"
