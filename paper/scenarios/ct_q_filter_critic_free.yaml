# ct_q_filter with the actor's Q term off: its control (the critic still chooses what is cloned).
extends: learned
sac: {demonstration_bc_q_filter: true, critic_free_actor: true}
departures:
  sac.demonstration_bc_q_filter: "the critic decides where imitating is worth it (Nair et al. 2018)"
