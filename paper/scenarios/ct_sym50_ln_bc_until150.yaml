# ct_sym50_ln with a cloning term of weight 10 falling linearly to 0 by episode 150.
extends: ct_sym50_ln
sac: {demonstration_bc: 10, demonstration_bc_until: 150}
departures:
  sac.demonstration_bc: "the demonstrated actions show the way at the start"
  sac.demonstration_bc_until: "after the demonstrations have shown the way, the final policy is SAC's own"
