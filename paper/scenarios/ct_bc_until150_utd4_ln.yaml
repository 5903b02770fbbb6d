# ct_bc_until150 (over competent) with four critic steps per env step with LayerNorm critics (RLPD's high update ratio).
extends: ct_bc_until150
sac: {critic_updates: 4, critic_layer_norm: true}
departures:
  sac.critic_layer_norm: "normalised critics make more critic steps per sample worth trying"
