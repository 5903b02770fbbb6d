# ct_bc_hold150_until200_cql1_mirror_terminal25 flown with each UAV's action drawn uniformly at half the steps (the
# paper's pulses at 0.2): the bench's middle rate (figures/critic_bench/argmax_pulse50/, rank correlation +0.2).
extends: ct_bc_hold150_until200_cql1_mirror_terminal25
exploration: {pulse_prob: 0.5}
departures:
  exploration.pulse_prob: "at 0.2 the replay shows the critic too few of a UAV's other actions before a crash to order them"
