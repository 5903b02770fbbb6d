# ct_bc_hold150_until200 with the critic target floored at the realised return (MCAC): the cloning weight held to 150, then to 0
# by episode 200: the last third of training is SAC's own, after the clone has formed.
extends: ../bases/competent
sac: {actor_gradient: own, demonstration_bc: 10, demonstration_bc_from: 150, demonstration_bc_until: 200, mc_return_bound: true}
train: {demonstrations: 400}
departures:
  train.demonstrations: "successful, collision-free transitions in the replay from the start, which 300 episodes of exploration rarely find"
  sac.demonstration_bc: "the critic alone does not teach the actor to leave the straight line; the demonstrated actions do"
  sac.demonstration_bc_until: "after the demonstrations have shown the way, the final policy is SAC's own"
  sac.demonstration_bc_from: "the clone forms first (annealed from the start it never flies); then the critic takes over"
  sac.mc_return_bound: "the critic barely tells a crash from a success; the returns the replay shows keep a successful path rated at its worth"
