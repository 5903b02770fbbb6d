# ct_bc_until150 (over competent) with the TD target sums 5 rewards (sac.n_step), so a crash's cost reaches the steps that lead to it sooner.
extends: ct_bc_until150
sac: {n_step: 5}
departures:
  sac.n_step: "the crash's cost reaches the states that lead to it in fewer backups"
