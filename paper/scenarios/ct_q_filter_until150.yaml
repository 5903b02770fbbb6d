# ct_q_filter with the cloning weight falling linearly to 0 by episode 150.
extends: ct_q_filter
sac: {demonstration_bc_until: 150}
departures:
  sac.demonstration_bc_until: "after the demonstrations have shown the way, the final policy is SAC's own"
