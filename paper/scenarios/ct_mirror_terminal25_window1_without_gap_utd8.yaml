# ct_mirror_terminal25_window1_without_gap_utd4 with 8 critic steps per actor step instead of 4 (critic_updates, an
# assumed value): 1 -> 4 steps took the held-out success from 50-55% to 70% and made SAC's critic order a crashing
# UAV's candidates as the bench's fixed-policy fits do, yet its spread before a crash stayed at half the bench's.
# Does twice the fitting per policy lift either? A probe, the baseline, run by its targets (about twice a utd4 run's
# critic cost).
extends: ct_mirror_terminal25_window1_without_gap_utd4
sac: {critic_updates: 8}
variants: [baseline]
