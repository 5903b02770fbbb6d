# A SLURM cluster without accounting (no slurmdbd: sacct has nothing to say, sacctmgr knows no accounts),
# layered over profiles/slurm, which keeps the executor, the jobs and the resources:
#   snakemake --workflow-profile profiles/slurm --profile profiles/slurm-noacct
# slurm-no-account: submit without -A. snakemake-executor-plugin-slurm 2.8.0 accepts the flag but does not
# read it yet: it tries to guess an account with sacct, warns, and submits without -A anyway.
# slurm-status-command: ask squeue for job states. squeue lists a finished job for MinJobAge seconds
# (`scontrol show config | grep MinJobAge`, 300 by default); the plugin uses squeue only where MinJobAge is at
# least 3x its first status-check delay (slurm-init-seconds-before-status-checks, 40 s by default), and
# falls back to sacct otherwise. tests/cluster/slurm_smoke.sh runs the smoke DAG with this pair.
slurm-no-account: true
slurm-status-command: squeue
