# ct_q_filter with the actor's Q term off: its control (the critic still chooses what is cloned).
extends: ../bases/competent
sac: {actor_gradient: own, demonstration_bc: 10, demonstration_bc_q_filter: true, critic_free_actor: true}
train: {demonstrations: 400}
departures:
  train.demonstrations: "successful, collision-free transitions in the replay from the start, which 300 episodes of exploration rarely find"
  sac.demonstration_bc: "the critic alone does not teach the actor to leave the straight line; the demonstrated actions do"
  sac.demonstration_bc_q_filter: "the critic decides where imitating is worth it (Nair et al. 2018)"
