# SLURM cluster: pip install snakemake-executor-plugin-slurm, then
#   snakemake --workflow-profile profiles/slurm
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
  train:
    cpus_per_task: 1
    mem_mb: 2500
    runtime: 240
  record:
    cpus_per_task: 1
    mem_mb: 1500
    runtime: 15
