# Ten seeds per variant: a supplementary check of how firm the 5-seed verdicts are (paper/REPLICATION.md,
# "How stable are the verdicts?"). Merged over config.yaml; only the seeds and the output folders change:
#   snakemake -j2 --configfile paper/ten_seeds.yaml
# The figures, table and claims go under figures/ten_seeds/ (committed), the aggregates under results/ten_seeds/;
# the 5-seed figures/ stay as they are. Runs are shared (results/runs/<hash>/): seeds 0-4 of the paper-scale
# DAG are reused as they are, so only seeds 5-9 train.
results: results/ten_seeds
figures: figures/ten_seeds
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
regimes: []
scenarios: []        # the competent scenario of config.yaml runs at 5 seeds only
