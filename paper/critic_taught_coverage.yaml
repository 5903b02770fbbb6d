# A screening of issue 44 on the critic-taught regime with the critic bench's pick (its configuration
# paper/scenarios/ct_bc_hold150_until200_cql1_mirror_terminal25.yaml, given first, is the main row):
#   snakemake -j2 scenarios --configfile paper/scenarios/ct_bc_hold150_until200_cql1_mirror_terminal25.yaml paper/critic_taught_coverage.yaml
# Does the coverage that let the bench's critics order a crashing UAV's candidate actions (figures/critic_bench/
# argmax_pulse80/) make SAC's critic teach? Every training step flown at pulse 0.5 or 0.8, or only the scripted
# demonstrations at 0.8; the candidate-search actor (4 draws) at the paper's pulses; and 2 counterfactual steps (not
# flown) beside each flown one (with the search on top, and 8 of them: the baseline only). Both critics, seed 0 (the
# main row's seed 0 is critic_taught_mirror's), the paper's episode rules on the held-out set. Last, crash-window branches:
# every candidate of a crashing UAV's own action at the crash's last 3 steps flown on (figures/critic_bench/argmax_window1/).
results: results/critic_taught_coverage
figures: figures/critic_taught_coverage
study: screening
seeds: [0]
record: {seeds: [0]}
regimes: []
scenarios: [ct_mirror_terminal25_pulse50, ct_mirror_terminal25_pulse80, ct_mirror_terminal25_demo_pulse80, ct_mirror_terminal25_candidates4, ct_mirror_terminal25_counterfactual2, ct_mirror_terminal25_counterfactual2_candidates4, ct_mirror_terminal25_counterfactual8, ct_mirror_terminal25_window1]
