# SLURM cluster: pip install snakemake-executor-plugin-slurm, then
#   snakemake --workflow-profile profiles/slurm
# A cluster without accounting (no slurmdbd) adds --profile profiles/slurm-noacct (squeue for job states).
# No partition or account is set here: jobs go to the cluster's default partition; add slurm_partition=NAME
# (and slurm_account=NAME) under default-resources where a cluster needs them.
# Tested: tests/cluster/slurm_smoke.sh runs the smoke DAG with this profile on a single-node SLURM.
# Training jobs go to the cluster, one CPU each; aggregation and plotting stay local (localrules in Snakefile).
executor: slurm
jobs: 20
rerun-incomplete: true
printshellcmds: true
latency-wait: 60
default-resources:
  cpus_per_task: 1
  mem_mb: 1000
  runtime: 15
set-resources:
  # From the paper-size runs' snakemake benchmarks (results/runs/*/benchmarks/train/*.tsv, 7 runs on a busy
  # 2-core Debian VM): peak RSS 408-433 MB; CPU time at most 6.6 min; wall 1.7-7.0 min (baseline) and
  # 6.9-13.0 min (attention, the longest beside other jobs). mem_mb 1000: over 2x that peak, and above the
  # ~750 MB a run would reach with its 500k-transition replay buffer full (388 MB at full size; a paper-size
  # run fills under a fifth of it). runtime 60 (minutes): 4.6x the slowest wall, 9x the CPU time, room for
  # slower cores and for the 4x-update scenarios (paper/scenarios/utd4.yaml) or paper/long_budget.yaml (5x
  # the episodes), about 26-33 CPU minutes. A job killed at its limit keeps its checkpoint: a rerun resumes it.
  train:
    cpus_per_task: 1
    mem_mb: 1000
    runtime: 60
  record:
    cpus_per_task: 1
    mem_mb: 1500
    runtime: 15
