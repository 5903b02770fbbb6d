# Departure: LayerNorm after each hidden layer of both critics (the paper's critics are plain 2 x 256 MLPs).
extends: ../bases/competent
sac: {critic_layer_norm: true}
departures:
  sac.critic_layer_norm: "normalised critics curb the Q overestimation the diagnostics show in the paper's MLPs"
