# ct_mirror_terminal25_window1_without_gap with 4 critic steps per actor step (critic_updates, an assumed value): on the
# bench a critic fitted on a fixed policy's data and window branches orders a crashing UAV's candidates, SAC's critic
# beside the same branches does not; the one step between them left is the policy moving under the critic. Four
# critic steps for each actor step let the critic fit each policy longer before it moves. The configuration of the
# regime paper/critic_taught_utd4.yaml (both critics x 5 seeds beside its critic-free control; about 7 minutes a
# baseline run and 20 an attention run on 2 AMD EPYC cores, two at a time).
extends: ct_mirror_terminal25_window1_without_gap
sac: {critic_updates: 4}
variants: [attention, baseline]
