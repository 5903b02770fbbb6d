# ct_bc_until150 (over competent) with a fixed entropy weight of 0.02 instead of the paper's 0.2.
extends: ct_bc_until150
sac: {alpha: 0.02}
departures:
  sac.alpha: "a ten times smaller entropy weight: the scaled reward dominates the soft target"
