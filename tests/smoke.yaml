# Smoke configuration: merged over config.yaml (snakemake --configfile tests/smoke.yaml, or a second --config),
# it runs every rule of the DAG in seconds. Only sizes change; the env and every paper constant stay as they are.
results: results/smoke
figures: results/smoke/figures
runs: results/smoke/runs
scenarios: []         # the smoke DAG runs the main config only (tests add scenarios)
regimes: []           # the paper's regimes are the committed figures; the smoke DAG compares none
allow_resized: true   # the sizes below are smaller than the paper's; every other paper value must still match
seeds: [0, 1]
env:
  max_steps: 40
sac:
  episodes: 12
  batch_size: 32
  hidden_sizes: [32, 32]
  buffer_size: 5000
  warmup_steps: 60
train:
  eval_every: 4
  eval_episodes: 2
  checkpoint_every: 4
record:
  seeds: [0]
  episodes: 2
stats:
  bootstrap_samples: 200
  bin_episodes: 4
