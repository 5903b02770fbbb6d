# ct_bc_hold150_until200_cql1_mirror_terminal25 with the candidate-search actor: each actor step also pulls the
# policy's mean toward the best of 4 uniform draws of each UAV's own action under Q_i, where it beats the mean's Q_i
# (weight 1). The critic bench's argmax read (figures/critic_bench/argmax/) finds the better actions before a crash a
# jump away from the flown one; a gradient step does not reach them, a search can, if Q orders them.
extends: ct_bc_hold150_until200_cql1_mirror_terminal25
sac: {actor_candidates: 4}
departures:
  sac.actor_candidates: "before a crash the better actions lie a jump away, which the gradient of Q does not reach"
