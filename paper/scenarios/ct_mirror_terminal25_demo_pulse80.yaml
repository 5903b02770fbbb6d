# ct_bc_hold150_until200_cql1_mirror_terminal25 with its 400 scripted demonstrations flown with each UAV's action
# drawn uniformly at 0.8 of the steps (the training's flights keep the paper's 0.2): the replay shows the critic the
# actions beside the scripted ones before a crash, as the critic bench's widest data did
# (figures/critic_bench/argmax_pulse80/: rank correlation with the exact Q +0.45, against +0.1 at 0.2), without
# flying the policy itself at random (ct_mirror_terminal25_pulse80 does, and its clone flies worse).
extends: ct_bc_hold150_until200_cql1_mirror_terminal25
train: {demonstration_pulse_prob: 0.8}
departures:
  train.demonstration_pulse_prob: "at 0.2 the replay shows the critic too few of a UAV's other actions before a crash to order them"
