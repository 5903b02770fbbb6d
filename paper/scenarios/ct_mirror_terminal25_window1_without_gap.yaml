# ct_mirror_terminal25_window1 without CQL's conservative gap: the held schedule (ct_bc_hold150_until200), the bench's
# pick and the crash-window branches. On the critic bench, on the regime's own policy's data with SAC's own target,
# the window branches teach the baseline critic the order of a crashing UAV's candidates (rank correlation +0.33) and
# the demonstrations in the replay keep it (+0.32), but the regime's conservative gap on the demonstrated states
# erases it (+0.14; figures/critic_bench/argmax_policy_regime/): does SAC's critic, fitted without the gap, learn it?
# A probe outside critic_taught_coverage's list (whose main config carries the gap, which a scenario cannot drop):
#   snakemake -j2 results/runs/HASH/{attention,baseline}/seed0/final_eval.csv \
#     --configfile paper/scenarios/ct_mirror_terminal25_window1_without_gap.yaml
extends: ct_bc_hold150_until200
sac: {critic_mirror: true, critic_terminal_share: 0.25}
train: {crash_window_branches: 1}
variants: [attention, baseline]
departures:
  sac.critic_mirror: "the critic memorises training layouts; the world's exact reflections give it four times as many"
  sac.critic_terminal_share: "a crash is 6% of the transitions and sets Q's spread; the critic sees it four times as often"
  train.crash_window_branches: "the critic learns the order of a crashing UAV's actions only where it sees each of them flown on from the crash's last steps"
