# ct_bc_until150 (over competent) with the critic's target floored at the realised return (MCAC).
extends: ../bases/competent
sac: {actor_gradient: own, demonstration_bc: 10, demonstration_bc_until: 150, mc_return_bound: true}
train: {demonstrations: 400}
departures:
  train.demonstrations: "successful, collision-free transitions in the replay from the start, which 300 episodes of exploration rarely find"
  sac.demonstration_bc: "the critic alone does not teach the actor to leave the straight line; the demonstrated actions do"
  sac.demonstration_bc_until: "after the demonstrations have shown the way, the final policy is SAC's own"
  sac.mc_return_bound: "the critic barely tells a crash from a success; the returns the replay shows keep a successful path rated at its worth"
