# Local runs (snakemake picks this workflow profile up by itself). Cluster keys live in profiles/slurm only.
cores: 2
# A killed training job keeps its checkpoint (outside the outputs); rerunning it resumes from there.
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
# Greedy job selection: the default ILP scheduler starts a CBC solver process for every selection, which costs
# time with a few hundred small jobs (the screening) and was seen to hang under heavy load.
scheduler: greedy
# The rules with a `run:` block (run_config, config_slice) write one small file each; without this snakemake
# spawns a whole new snakemake process per such job (about 2.5 s each), with it they run in a thread.
force-use-threads: true
