# ct_bc_until150 (over competent) with the TD target sums 5 rewards (sac.n_step), so a crash's cost reaches the steps that lead to it sooner.
extends: ../bases/competent
sac: {actor_gradient: own, demonstration_bc: 10, demonstration_bc_until: 150, n_step: 5}
train: {demonstrations: 400}
departures:
  train.demonstrations: "successful, collision-free transitions in the replay from the start, which 300 episodes of exploration rarely find"
  sac.demonstration_bc: "the critic alone does not teach the actor to leave the straight line; the demonstrated actions do"
  sac.demonstration_bc_until: "after the demonstrations have shown the way, the final policy is SAC's own"
  sac.n_step: "the crash's cost reaches the states that lead to it in fewer backups"
