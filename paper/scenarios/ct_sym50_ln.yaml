# Over competent: RLPD's symmetric sampling (Ball et al. 2023): 400 scripted episodes in their own buffer, half of
# every update batch drawn from them, LayerNorm critics, the own actor gradient, no cloning term: only the critic
# carries what the demonstrations show.
extends: ../bases/competent
sac: {actor_gradient: own, critic_layer_norm: true, demonstration_share: 0.5}
train: {demonstrations: 400}
departures:
  train.demonstrations: "successful, collision-free transitions in the replay from the start, which 300 episodes of exploration rarely find"
  sac.demonstration_share: "symmetric sampling keeps the demonstrations in every batch however large the online replay grows (RLPD)"
  sac.critic_layer_norm: "RLPD's critics are normalised: the demonstrations' returns stay in range"
