# ct_bc_hold150_until200 with four critic steps per env step and LayerNorm critics (RLPD's high update ratio).
extends: ct_bc_hold150_until200
sac: {critic_updates: 4, critic_layer_norm: true}
departures:
  sac.critic_layer_norm: "normalised critics make more critic steps per sample worth trying"
