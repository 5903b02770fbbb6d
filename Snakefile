# The reproduction DAG: env validation -> seeded training runs -> aggregation -> Figures 3-4, the success
# curve, the results table and the claims verdicts -> rerun recordings, Fig. 1 and the attention figure.
#
#   snakemake -j2                                   paper scale (config.yaml)
#   snakemake -j2 --configfile tests/smoke.yaml     smoke DAG, everything under results/smoke/
#   snakemake -j2 --configfile OVERLAY.yaml         any overlay; runs it shares with others are reused
#   snakemake -j2 scenarios                         only the scenarios named in `scenarios` (paper/scenarios/)
#   snakemake -j2 peers                             SB3's SAC beside ours, per configuration (figures/peer.csv)
#   snakemake -j2 redraw                            every committed figure from its committed source data, no runs
#                                                   (drawn where figures/redrawn.sha256 does not vouch for it)
#
# Stages live in rules/: common.smk (config, scenarios, paths), train.smk, analysis.smk, episodes.smk,
# screening.smk (the summary of the named scenarios), peers.smk (the imitation reference and the peer learners).
# Every job runs `python -m replication <command>` on a config file holding exactly the sections it reads,
# so a config change reruns exactly the jobs that read it (see rules/common.smk).
# Lint note: `snakemake --lint` asks for a conda:/container: environment per rule; the environment is
# the installed `replication` package (pyproject.toml and constraints.txt pin every dependency), so there is none.

import snakemake
from snakemake.utils import min_version

from replication.scheduler_timers import keep_one_timer

min_version("9.0")
# snakemake 9.27.1's loop leaves one more timer per finished job; long studies keep one (docs/dag.md)
keep_one_timer(snakemake.__version__)


configfile: "config.yaml"


report: "rules/report/workflow.rst"


include: "rules/common.smk"


localrules:
    all,
    scenarios,
    run_config,
    config_slice,
    aggregate,
    curve,
    table,
    claims,
    reference,
    verdicts,
    peers,
    peer_table,
    departures,
    redraw,


rule all:
    input:
        [target for s in SCENARIOS for target in targets(s)],
        summary_targets,


rule scenarios:
    input:
        [target for s in NAMED for target in targets(s)],
        summary_targets,


# Not part of `all`: it reads only what is committed (each figure's source data beside it) and writes the figures.
# It draws what the record figures/redrawn.sha256 does not vouch for, and one figure of each kind to bear the record
# out on this machine; `python -m replication redraw --all` draws every one (docs/redraw.md).
rule redraw:
    log:
        f"{LOGS}/redraw.log",
    # Its figures are drawn in parallel, one worker process per thread; snakemake gives a local run at most its
    # --cores. Not workflow.cores: an executor that sets no --cores (the SLURM profile) refuses a workflow that reads it.
    threads: 2
    shell:
        "python -m replication redraw --jobs {threads} figures > {log} 2>&1"


include: "rules/peers.smk"
include: "rules/train.smk"
include: "rules/analysis.smk"
include: "rules/episodes.smk"
include: "rules/screening.smk"
