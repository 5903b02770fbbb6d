# Where the critic's outputs go when it is given four steps on each policy (issue 44; its configuration is
# paper/scenarios/ct_mirror_terminal25_window1_without_gap_utd4.yaml, given first):
#   snakemake -j2 --configfile paper/scenarios/ct_mirror_terminal25_window1_without_gap_utd4.yaml paper/critic_taught_utd4.yaml
# The critic-taught schedule (ct_bc_hold150_until200) with the critic bench's pick (mirror, a quarter terminal), the
# crash-window branches in the replay, no conservative gap, and four critic steps per actor step: the first regime
# whose SAC critic orders a crashing UAV's candidates as the bench's fixed-policy fits do. Both critics x 5 seeds
# beside its critic-free control (paper/scenarios/ct_mirror_terminal25_window1_without_gap_utd4_critic_free.yaml,
# figures/critic_taught_utd4/<control>/) and what the critic adds, paired by seed (figures/critic_taught_utd4/
# critic_adds.*); figures/verdicts.md compares it as the regime critic_taught_utd4_5_seeds.
results: results/critic_taught_utd4
figures: figures/critic_taught_utd4
regimes: []
scenarios: [ct_mirror_terminal25_window1_without_gap_utd4_critic_free]
