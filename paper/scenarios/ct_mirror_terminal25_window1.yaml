# ct_bc_hold150_until200_cql1_mirror_terminal25 with crash-window branches: after every training episode that ends in
# an obstacle crash, from each of its last 3 flown states, every candidate of each crashing UAV's own action (the
# flown one, then a 5 x 5 grid of its action box, the others' as flown) flown on by the policy to the episode's end,
# once, in a second env replayed there; stored in the replay, never flown. On the critic bench the same branches
# beside a fixed behaviour's data let the attention critic order those candidates on held-out layouts (rank
# correlation +0.44, figures/critic_bench/argmax_window1/), where coverage at every step left both critics blind.
extends: ct_bc_hold150_until200_cql1_mirror_terminal25
train: {crash_window_branches: 1}
departures:
  train.crash_window_branches: "the critic learns the order of a crashing UAV's actions only where it sees each of them flown on from the crash's last steps"
