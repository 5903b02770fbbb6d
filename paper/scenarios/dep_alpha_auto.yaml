# Departure: a learned entropy coefficient (the paper fixes alpha = 0.2), target entropy -act_dim, from 0.2.
extends: ../bases/competent
sac: {alpha: auto}
departures:
  sac.alpha: "alpha learned towards the target entropy -2: a fixed 0.2 may keep the policy too random to steer"
