# ct_mirror_terminal25_window1_without_gap_utd4 with the bench's largest pull on the crash, DroQ's critic (Hiraoka et
# al. 2022) at 64 x 64: on the bench's mix data it gives the largest drop before a crash (spread ratio 0.67 / 0.64),
# and at one critic step in SAC it raised the drop (0.71-0.75 attention, 0.59-0.60 baseline, against 0.43-0.65
# without) but not the policy. Four critic steps made SAC's critic order a crashing UAV's candidates; does a larger
# drop beside them lift the policy past 70%?
# A probe, the baseline, run by its targets; the actor keeps the paper's 256 x 256.
extends: ct_mirror_terminal25_window1_without_gap_utd4
sac: {critic_hidden_sizes: [64, 64], critic_dropout: 0.01, critic_layer_norm: true}
variants: [baseline]
departures:
  sac.critic_hidden_sizes: "DroQ's small critic: on the bench the narrow fit drops most before a crash"
  sac.critic_dropout: "DroQ's dropout: on the bench the critic design with the largest drop before a crash"
  sac.critic_layer_norm: "DroQ normalises each hidden layer beside its dropout"
