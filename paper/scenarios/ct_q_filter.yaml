# The learned regime (over competent) with Nair et al.'s Q filter: a demonstrated action is cloned only where the critic rates it above the policy's.
extends: learned
sac: {demonstration_bc_q_filter: true}
departures:
  sac.demonstration_bc_q_filter: "the critic decides where imitating is worth it (Nair et al. 2018)"
variants: [attention, baseline]
