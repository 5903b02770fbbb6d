# The reproduction DAG: env validation -> seeded training runs -> aggregation -> Figures 3-4, the success
# curve, the results table and the claims verdicts -> rerun recordings, Fig. 1 and the attention figure.
#
#   snakemake -j2                                   paper scale (config.yaml)
#   snakemake -j2 --configfile tests/smoke.yaml     smoke DAG, everything under results/smoke/
#
# Every rule calls `python -m replication <command>` with the config *files* (never config values) on
# its command line, so a job sees exactly the merged config that snakemake validated here.
# Lint note: `snakemake --lint` asks for a conda:/container: environment per rule; the environment is
# the installed `replication` package (pyproject.toml pins every dependency), so there is none.

import os
import shlex

from snakemake.exceptions import WorkflowError
from snakemake.utils import min_version, validate

import replication.config as rc

min_version("9.0")


configfile: "config.yaml"


try:  # one line per problem, naming the key, the value and what was expected; then snakemake's own check
    rc.validate(config)
except rc.ConfigError as exc:
    raise WorkflowError(str(exc))
validate(config, str(rc.schema_path()))

# config.yaml first, then every --configfile, in order: the same merge snakemake did.
CONFIG_FILES = ["config.yaml", *[str(f) for f in workflow.overwrite_configfiles]]
if rc.load(CONFIG_FILES) != config:
    raise WorkflowError(
        "--config KEY=VALUE overrides cannot reach the jobs: put them in a YAML file and pass --configfile FILE"
    )
CONFIG_ARGS = " ".join(f"--config {shlex.quote(f)}" for f in CONFIG_FILES)

RESULTS = config["results"]
FIGURES = config["figures"]
VARIANTS = config["variants"]
SEEDS = config["seeds"]
RECORD_SEEDS = config["record"]["seeds"]
SAMPLE_SEED = (RECORD_SEEDS or SEEDS)[0]  # the run drawn in Fig. 1 and the attention figure
RUN = f"{RESULTS}/runs/{{variant}}/seed{{seed}}"
CAPTIONS = "replication/report"
REPORT_FIGURES = "Figures"


wildcard_constraints:
    variant="|".join(VARIANTS),
    seed=r"\d+",


localrules:
    all,
    aggregate,
    figure3,
    figure4,
    success_curve,
    table,
    claims,


rule all:
    input:
        f"{RESULTS}/env_spec.json",
        expand(f"{FIGURES}/{{name}}.{{ext}}", name=["fig3_reward", "fig4_steps", "success_rate"], ext=["png", "svg"]),
        expand(f"{FIGURES}/table1_results.{{ext}}", ext=["md", "csv"]),
        expand(f"{FIGURES}/claims.{{ext}}", ext=["md", "csv"]),
        expand(f"{RESULTS}/recordings/{{variant}}_seed{{seed}}.rrd", variant=VARIANTS, seed=RECORD_SEEDS),
        expand(f"{FIGURES}/{{name}}.{{ext}}", name=["fig1_episode", "attention_weights"], ext=["png", "svg"])
        if "attention" in VARIANTS
        else [],


rule validate_env:
    input:
        configs=CONFIG_FILES,
        spec="paper/spec.yaml",
    output:
        f"{RESULTS}/env_spec.json",
    params:
        config=CONFIG_ARGS,
    log:
        f"{RESULTS}/logs/validate_env.log",
    shell:
        # --allow-resized: reduced runs (tests/smoke.yaml) may shrink sizes and budgets; every other paper value
        # (world, dynamics, rewards, hyperparameters) must match the spec or the DAG stops here.
        "python -m replication validate-env {params.config} --spec {input.spec} --allow-resized --out {output} > {log} 2>&1"


rule train:
    input:
        # ancient(): training waits for the env validation but is not redone when only the report changes.
        ancient(rules.validate_env.output),
    output:
        episodes=f"{RUN}/episodes.csv",
        eval=f"{RUN}/eval.csv",
        provenance=f"{RUN}/provenance.json",
        model=f"{RUN}/model.pt",
    params:
        config=CONFIG_ARGS,
        out=lambda w, output: os.path.dirname(output.episodes),
        # Outside the outputs: a failed or killed job loses its outputs, not its checkpoint, so
        # `snakemake --rerun-incomplete` (on by default in profiles/default) resumes it.
        checkpoint=f"{RESULTS}/checkpoints/{{variant}}_seed{{seed}}.pt",
        # A rerun trigger only (not on the command line): the hash of everything that shapes a run's bytes.
        config_hash=rc.config_hash(config),
    threads: 1
    resources:
        mem_mb=2500,
        runtime=240,
    log:
        f"{RESULTS}/logs/train/{{variant}}_seed{{seed}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/train/{{variant}}_seed{{seed}}.tsv"
    shell:
        "python -m replication train {params.config} --variant {wildcards.variant} --seed {wildcards.seed}"
        " --out {params.out} --checkpoint {params.checkpoint} > {log} 2>&1"


rule aggregate:
    input:
        episodes=expand(f"{RUN}/episodes.csv", variant=VARIANTS, seed=SEEDS),
        evals=expand(f"{RUN}/eval.csv", variant=VARIANTS, seed=SEEDS),
    output:
        episodes=f"{RESULTS}/episodes.parquet",
        eval=f"{RESULTS}/eval.parquet",
    params:
        runs=lambda w, input: [os.path.dirname(f) for f in input.episodes],
    log:
        f"{RESULTS}/logs/aggregate.log",
    shell:
        "python -m replication aggregate --runs {params.runs} --episodes-out {output.episodes}"
        " --eval-out {output.eval} > {log} 2>&1"


def curve_shell(kind):
    return (
        f"python -m replication figure {{params.config}} --kind {kind} --episodes {{input}}"
        " --out-png {output.png} --out-svg {output.svg} > {log} 2>&1"
    )


rule figure3:
    input:
        rules.aggregate.output.episodes,
    output:
        png=report(f"{FIGURES}/fig3_reward.png", caption=f"{CAPTIONS}/fig3_reward.rst", category=REPORT_FIGURES),
        svg=f"{FIGURES}/fig3_reward.svg",
    params:
        config=CONFIG_ARGS,
    log:
        f"{RESULTS}/logs/figures/fig3_reward.log",
    shell:
        curve_shell("reward")


rule figure4:
    input:
        rules.aggregate.output.episodes,
    output:
        png=report(f"{FIGURES}/fig4_steps.png", caption=f"{CAPTIONS}/fig4_steps.rst", category=REPORT_FIGURES),
        svg=f"{FIGURES}/fig4_steps.svg",
    params:
        config=CONFIG_ARGS,
    log:
        f"{RESULTS}/logs/figures/fig4_steps.log",
    shell:
        curve_shell("steps")


rule success_curve:
    input:
        rules.aggregate.output.episodes,
    output:
        png=report(f"{FIGURES}/success_rate.png", caption=f"{CAPTIONS}/success_rate.rst", category=REPORT_FIGURES),
        svg=f"{FIGURES}/success_rate.svg",
    params:
        config=CONFIG_ARGS,
    log:
        f"{RESULTS}/logs/figures/success_rate.log",
    shell:
        curve_shell("success")


rule table:
    input:
        episodes=rules.aggregate.output.episodes,
        eval=rules.aggregate.output.eval,
    output:
        md=report(f"{FIGURES}/table1_results.md", caption=f"{CAPTIONS}/table1_results.rst", category="Results"),
        csv=f"{FIGURES}/table1_results.csv",
    params:
        config=CONFIG_ARGS,
    log:
        f"{RESULTS}/logs/table.log",
    shell:
        "python -m replication table {params.config} --episodes {input.episodes} --eval {input.eval}"
        " --out-md {output.md} --out-csv {output.csv} > {log} 2>&1"


rule claims:
    input:
        episodes=rules.aggregate.output.episodes,
        eval=rules.aggregate.output.eval,
        claims="paper/claims.yaml",
        provenance=expand(f"{RUN}/provenance.json", variant=VARIANTS, seed=SEEDS),
    output:
        md=report(f"{FIGURES}/claims.md", caption=f"{CAPTIONS}/claims.rst", category="Results"),
        csv=f"{FIGURES}/claims.csv",
    params:
        config=CONFIG_ARGS,
        runs=lambda w, input: [os.path.dirname(f) for f in input.provenance],
    log:
        f"{RESULTS}/logs/claims.log",
    shell:
        "python -m replication claims {params.config} --episodes {input.episodes} --eval {input.eval}"
        " --claims {input.claims} --runs {params.runs} --out-md {output.md} --out-csv {output.csv} > {log} 2>&1"


rule record:
    input:
        f"{RUN}/model.pt",
    output:
        f"{RESULTS}/recordings/{{variant}}_seed{{seed}}.rrd",
    params:
        config=CONFIG_ARGS,
        run=lambda w, input: os.path.dirname(input[0]),
    log:
        f"{RESULTS}/logs/record/{{variant}}_seed{{seed}}.log",
    shell:
        "python -m replication record {params.config} --run {params.run} --out {output} > {log} 2>&1"


rule episode_figure:
    input:
        expand(f"{RUN}/model.pt", variant="attention", seed=SAMPLE_SEED),
    output:
        png=report(f"{FIGURES}/fig1_episode.png", caption=f"{CAPTIONS}/fig1_episode.rst", category=REPORT_FIGURES),
        svg=f"{FIGURES}/fig1_episode.svg",
    params:
        config=CONFIG_ARGS,
        run=lambda w, input: os.path.dirname(input[0]),
    log:
        f"{RESULTS}/logs/figures/fig1_episode.log",
    shell:
        "python -m replication episode-figure {params.config} --run {params.run}"
        " --out-png {output.png} --out-svg {output.svg} > {log} 2>&1"


rule attention_figure:
    input:
        expand(f"{RUN}/model.pt", variant="attention", seed=SAMPLE_SEED),
    output:
        png=report(
            f"{FIGURES}/attention_weights.png", caption=f"{CAPTIONS}/attention_weights.rst", category=REPORT_FIGURES
        ),
        svg=f"{FIGURES}/attention_weights.svg",
    params:
        config=CONFIG_ARGS,
        run=lambda w, input: os.path.dirname(input[0]),
    log:
        f"{RESULTS}/logs/figures/attention_weights.log",
    shell:
        "python -m replication attention-figure {params.config} --run {params.run}"
        " --out-png {output.png} --out-svg {output.svg} > {log} 2>&1"
