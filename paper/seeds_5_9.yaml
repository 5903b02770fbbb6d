# Seeds 5-9 alone: the literal regime's replicate on five other seeds (figures/replicates/seeds-5-9/). Merged over
# config.yaml; only the seeds and the output folders change. The runs are the ten-seed study's (results/runs/<hash>/
# is shared), so nothing trains once paper/ten_seeds.yaml has run:
#   snakemake -j2 results/seeds_5_9/figures/claims.csv --configfile paper/seeds_5_9.yaml
#   cp results/seeds_5_9/figures/{claims,table1_results,reference}.csv figures/replicates/seeds-5-9/
# A 5-seed verdict that moves on five other seeds was never firm (figures/verdicts.md says which held).
results: results/seeds_5_9
figures: results/seeds_5_9/figures
seeds: [5, 6, 7, 8, 9]
record: {seeds: [5]}
regimes: []
scenarios: []
