# ct_sym50_ln with a cloning term of weight 10 falling linearly to 0 by episode 150.
extends: ../bases/competent
sac: {actor_gradient: own, critic_layer_norm: true, demonstration_share: 0.5, demonstration_bc: 10, demonstration_bc_until: 150}
train: {demonstrations: 400}
departures:
  train.demonstrations: "successful, collision-free transitions in the replay from the start, which 300 episodes of exploration rarely find"
  sac.demonstration_share: "symmetric sampling keeps the demonstrations in every batch however large the online replay grows (RLPD)"
  sac.critic_layer_norm: "RLPD's critics are normalised: the demonstrations' returns stay in range"
  sac.demonstration_bc: "the demonstrated actions show the way at the start"
  sac.demonstration_bc_until: "after the demonstrations have shown the way, the final policy is SAC's own"
