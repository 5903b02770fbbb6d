# ct_bc_hold150_until200 with the critic's target floored at the realised return (MCAC).
extends: ct_bc_hold150_until200
sac: {mc_return_bound: true}
departures:
  sac.mc_return_bound: "the critic barely tells a crash from a success; the returns the replay shows keep a successful path rated at its worth"
