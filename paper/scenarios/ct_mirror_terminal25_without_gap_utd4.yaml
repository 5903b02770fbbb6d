# The ablation of ct_mirror_terminal25_window1_without_gap_utd4: the same (the held schedule without CQL's gap, the
# bench's pick, 4 critic steps per actor step) without the crash-window branches. Is it the critic's longer fit on each
# policy alone, or that beside the branches? The baseline, seed 0, run by its targets.
extends: ct_bc_hold150_until200
sac: {critic_mirror: true, critic_terminal_share: 0.25, critic_updates: 4}
variants: [baseline]
departures:
  sac.critic_mirror: "the critic memorises training layouts; the world's exact reflections give it four times as many"
  sac.critic_terminal_share: "a crash is 6% of the transitions and sets Q's spread; the critic sees it four times as often"
