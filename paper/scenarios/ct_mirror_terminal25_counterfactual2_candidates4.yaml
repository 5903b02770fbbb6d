# ct_mirror_terminal25_counterfactual2 with the candidate-search actor (4 draws, weight 1): the counterfactual steps
# show the critic a UAV's other actions at the states its policy visits, and the search lets the actor jump to the
# best of them, where Q's gradient does not lead. The baseline critic only (a probe: the two levers together).
extends: ct_mirror_terminal25_counterfactual2
sac: {actor_candidates: 4}
variants: [baseline]
departures:
  sac.actor_candidates: "before a crash the better actions lie a jump away, which the gradient of Q does not reach"
