# ct_mirror_terminal25_window1_without_gap with 4 critic steps per actor step (critic_updates, an assumed value): on the
# bench a critic fitted on a fixed policy's data and window branches orders a crashing UAV's candidates, SAC's critic
# beside the same branches does not; the one step between them left is the policy moving under the critic. Four
# critic steps for each actor step let the critic fit each policy longer before it moves. The baseline only (an
# attention run would take about an hour), seed 0, run by its targets as the scenario it extends.
extends: ct_mirror_terminal25_window1_without_gap
sac: {critic_updates: 4}
variants: [baseline]
