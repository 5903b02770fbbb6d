# Where the learned regime's outputs go (its configuration is paper/scenarios/learned.yaml, given first):
#   snakemake -j2 --configfile paper/scenarios/learned.yaml paper/learned.yaml
# The figures, table, claims, diagnostics, attention figure, departures.md and recordings go under figures/learned/
# (committed; figures/verdicts.md compares it as the regime learned_5_seeds), the aggregates under results/learned/.
# Runs are shared (results/runs/<hash>/): the baseline's seeds 0-1 are the departures screening's row `learned`.
# Beside it, its critic-free control (paper/scenarios/ct_critic_free.yaml: the same runs with the actor's Q term
# off, in figures/learned/ct_critic_free/) and what the critic adds, paired by seed (figures/learned/critic_adds.*).
results: results/learned
figures: figures/learned
regimes: []
scenarios: [ct_critic_free]
