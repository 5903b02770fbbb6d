# ct_bc_hold150_until200_cql1_mirror_terminal25 flown with each UAV's action drawn uniformly at 0.8 of the steps
# (the paper's pulses at 0.2): on the critic bench (figures/critic_bench/argmax_pulse80/) data this wide let both
# critics order the crashing UAV's candidate actions (rank correlation with the exact Q +0.45, against +0.1 at 0.2).
extends: ct_bc_hold150_until200_cql1_mirror_terminal25
exploration: {pulse_prob: 0.8}
departures:
  exploration.pulse_prob: "at 0.2 the replay shows the critic too few of a UAV's other actions before a crash to order them"
