# own_gradient with normalised critics and four critic steps per env step (critic_updates is an assumed value,
# K_critic of Algorithm 1; without LayerNorm, utd4 deepened the overestimation): more learning per sample.
extends: ../bases/competent
sac: {actor_gradient: own, critic_layer_norm: true, critic_updates: 4}
departures:
  sac.critic_layer_norm: "normalised critics make more critic steps per sample worth trying"
