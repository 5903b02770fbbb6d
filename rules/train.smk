# Training stage: one folder per run configuration, runs/<hash>/, holding its config, its env validation
# and one folder per (variant, seed) run. Every rule here reads only the run sections (env, sac,
# exploration, train), so any overlay or scenario with the same values reuses these files as they are.


rule run_config:
    output:
        f"{RUNS}/{{hash}}/config.yaml",
    log:
        f"{RUNS}/{{hash}}/logs/run_config.log",
    run:
        # The file's name is the hash of its content: it never needs rewriting, only writing once.
        write_config(output[0], log[0], RUN_CONFIGS[wildcards.hash], rc.RUN_SECTIONS)


rule validate_env:
    input:
        config=rules.run_config.output,
    output:
        f"{RUNS}/{{hash}}/env_spec.json",
    params:
        spec=SPEC,
        # The spec is a param, not an input: only its entries in the run sections trigger a rerun (entries of other
        # sections do not), and what the test puts back where the run departs on a training-scoped value.
        spec_entries=run_spec_entries,
        # Reduced runs (tests/smoke.yaml) may shrink sizes and budgets; every other paper value (world,
        # dynamics, rewards, hyperparameters) must match the spec or the DAG stops here.
        allow_resized="--allow-resized" if config["allow_resized"] else "",
        # The paper values its scenario changes on purpose (`departures`): reported in env_spec.json, not refused.
        departures=lambda w: " ".join(f"--departure {k}" for k in run_departures(RUN_CONFIGS[w.hash])),
    log:
        f"{RUNS}/{{hash}}/logs/validate_env.log",
    shell:
        "python -m replication validate-env --config {input.config} --spec {params.spec} {params.allow_resized}"
        " {params.departures} --out {output} > {log} 2>&1"


rule train:
    input:
        config=rules.run_config.output,
        env_spec=rules.validate_env.output,  # its bytes depend on the run sections only
    output:
        episodes=f"{RUN}/episodes.csv",
        eval=f"{RUN}/eval.csv",
        provenance=f"{RUN}/provenance.json",
        model=f"{RUN}/model.pt",
        diagnostics=f"{RUN}/diagnostics.csv",
    params:
        out=lambda w, output: os.path.dirname(output.episodes),
        # Outside the outputs: a failed or killed job loses its outputs, not its checkpoint, so
        # `snakemake --rerun-incomplete` (on by default in profiles/default) resumes it.
        checkpoint=f"{RUNS}/{{hash}}/checkpoints/{{variant}}_seed{{seed}}.pt",
    threads: 1
    resources:
        mem_mb=2500,
        runtime=240,
    log:
        f"{RUNS}/{{hash}}/logs/train/{{variant}}_seed{{seed}}.log",
    benchmark:
        f"{RUNS}/{{hash}}/benchmarks/train/{{variant}}_seed{{seed}}.tsv"
    shell:
        "python -m replication train --config {input.config} --variant {wildcards.variant} --seed {wildcards.seed}"
        " --out {params.out} --checkpoint {params.checkpoint} > {log} 2>&1"


rule final_eval:
    input:
        config=rules.run_config.output,
        model=f"{RUN}/model.pt",
    output:
        f"{RUN}/final_eval.csv",
    params:
        run=lambda w, input: os.path.dirname(input.model),
    log:
        f"{RUNS}/{{hash}}/logs/final_eval/{{variant}}_seed{{seed}}.log",
    shell:
        "python -m replication final-eval --config {input.config} --run {params.run} --variant {wildcards.variant}"
        " --seed {wildcards.seed} --out {output} > {log} 2>&1"
