# ct_mirror_terminal25_window1_without_gap_utd4 with the candidate-search actor: each actor step also pulls the
# policy's mean toward the best of 8 uniform draws of each UAV's own action under Q_i, where it beats the mean's Q_i
# (weight 1). With 4 critic steps on each policy and the crash-window branches, SAC's own critic orders a crashing
# UAV's candidate actions as the bench's fixed-policy fits do (rank correlation +0.43 to +0.50), yet its local slope
# barely points toward the better ones; a search can follow an order that a gradient step does not reach. A probe,
# the baseline, run by its targets.
extends: ct_mirror_terminal25_window1_without_gap_utd4
sac: {actor_candidates: 8}
variants: [baseline]
departures:
  sac.actor_candidates: "before a crash the better actions lie a jump away, which the gradient of Q does not reach"
