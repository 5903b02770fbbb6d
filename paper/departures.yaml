# Screening of the departures (issue "Beyond the paper"): each scenario (paper/scenarios/dep_*.yaml, own_*.yaml) switches on
# departure knobs, each listed under its `departures:` with a reason, on top of the competent configuration,
# baseline critic x 2 seeds, the paper's 300 episodes:
#   snakemake -j2 scenarios --configfile paper/departures.yaml
# The main config here is competent itself (it extends paper/bases/competent.yaml), so every scenario file names
# only what it changes. Outputs: results/departures/NAME/,
# figures/departures/NAME/ and the summary figures/departures/summary.{csv,md}. Every held-out test, reference
# and claim runs under the paper's episode rules (the first collision ends the episode, the paper's reward).
results: results/departures
figures: figures/departures
variants: [baseline]
seeds: [0, 1]
record: {seeds: [0]}
regimes: []
# Single changes first; then combinations chosen from them (own_gradient was the only single change that helped);
# then, as none of those came near the target, demonstrations (alone and with own_gradient); then, from the
# diagnostics of own_push_back (UAVs that bump their way to the target), crash tolerance with a heavier penalty;
# then a dearer crash under the paper's rules (own_penalty) and SAC's own exploration (own_sac_exploration); last,
# a behaviour-cloning term on the demonstrations, weight 1 and 10 on 200 of them (learned_demonstrations200), and
# weight 10 on 400 (learned: the learned regime's configuration).
scenarios: [competent, dep_n_step, dep_alpha_auto, dep_layer_norm, dep_proximity, dep_push_back, own_gradient,
  own_n_step_ln, own_ln_utd4, own_push_back, own_budget, dep_demonstrations, own_demonstrations,
  own_push_back_penalty, own_penalty, own_sac_exploration, own_demonstrations_bc1,
  learned_demonstrations200, learned]
extends: bases/competent
