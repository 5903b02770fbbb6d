# own_gradient (the best single change of the screening) with 3-step returns and normalised critics.
extends: ../bases/competent
sac: {actor_gradient: own, n_step: 3, critic_layer_norm: true}
departures:
  sac.n_step: "3-step returns carry the completion and collision rewards back faster than one-step TD"
  sac.critic_layer_norm: "normalised critics curb the Q overestimation the diagnostics show in the paper's MLPs"
