# Ten seeds per variant: a supplementary check of how firm the 5-seed verdicts are (paper/REPLICATION.md,
# "How stable are the verdicts?"). Merged over config.yaml; only the seeds and the output folders change:
#   snakemake -j2 --configfile paper/ten_seeds.yaml
# Runs go under results/ten_seeds/ and the figures, table and claims under figures/ten_seeds/ (committed);
# the 5-seed figures/ stay as they are. Copying the five paper-scale runs (results/runs, results/env_spec.json,
# results/recordings) there first saves retraining seeds 0-4.
results: results/ten_seeds
figures: figures/ten_seeds
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
