# ct_bc_hold150_until200_cql1_mirror_terminal25 with 2 counterfactual transitions per training step: from each flown
# state, the step one UAV's other action (a uniform draw, the others as flown) would have made, taken in a second env
# replayed to that state and stored in the replay, never flown. The critic bench's critics order a crashing UAV's
# actions only where the data show them (figures/critic_bench/argmax_pulse80/), and flying wider pulses spoils the
# policy's data (figures/critic_taught_coverage/); a step not flown covers them at the states the policy visits.
extends: ct_bc_hold150_until200_cql1_mirror_terminal25
train: {counterfactual_actions: 2}
departures:
  train.counterfactual_actions: "the critic sees too few of a UAV's other actions before a crash to order them, and flying them spoils the data"
