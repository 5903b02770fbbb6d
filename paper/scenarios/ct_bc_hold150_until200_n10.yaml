# ct_bc_hold150_until200 with 10-step returns (sac.n_step): most of an episode's rewards, the crash included, are in
# the target itself instead of reaching the critic through ten bootstraps.
extends: ct_bc_hold150_until200
sac: {n_step: 10}
departures:
  sac.n_step: "the critic over-rates crash courses; a crash's cost reaches the steps that lead to it in one backup"
