# Peer stage: is the learner the limit? Per scenario (configuration), the imitation reference (our actor fitted
# to the scripted controller, for reference.csv), and stable-baselines3's SAC, centralised, per learner x seed;
# both on the budget of the scenario's baseline runs (their provenance). The target `peers` (not part of `all`)
# runs every peer and writes {figures}/peer.csv beside our two critics' rows; the success curves and the verdicts
# read that committed table when it is there (a param holding its hash: a new table redraws them).

# Its names and input functions are in rules/common.smk (`snakemake --lint`: rules apart from functions).


rule peers:
    input:
        PEER_TABLE,


rule imitation:
    input:
        config=run_config_of,
        budget=budget_provenance,
    output:
        final="{results}/imitation/final_eval.csv",
        provenance="{results}/imitation/provenance.json",
    params:
        runs=lambda w, input: [os.path.dirname(f) for f in input.budget],
        out=lambda w, output: os.path.dirname(output.final),
        seed=IMITATION_SEED,
    log:
        "{results}/logs/imitation.log",
    shell:
        "python -m replication imitation --config {input.config} --seed {params.seed} --budget-runs {params.runs}"
        " --out {params.out} > {log} 2>&1"


rule peer:
    input:
        config=run_config_of,
        budget=budget_provenance,
    output:
        final="{results}/peers/{learner}/seed{seed}/final_eval.csv",
        provenance="{results}/peers/{learner}/seed{seed}/provenance.json",
    params:
        runs=lambda w, input: [os.path.dirname(f) for f in input.budget],
        out=lambda w, output: os.path.dirname(output.final),
    threads: 1
    resources:
        mem_mb=2500,
        runtime=60,
    log:
        "{results}/logs/peer/{learner}_seed{seed}.log",
    shell:
        "python -m replication peer --config {input.config} --learner {wildcards.learner} --seed {wildcards.seed}"
        " --budget-runs {params.runs} --out {params.out} > {log} 2>&1"


rule peer_table:
    input:
        config=f"{MAIN.results}/config/peer-table.yaml",
        finals=[f for s in SCENARIOS for f in run_files(s, "final_eval.csv")]
        + [f"{d}/final_eval.csv" for s in SCENARIOS for d in peer_runs(s)],
        provenance=[f for s in SCENARIOS for f in run_files(s, "provenance.json")]
        + [f"{d}/provenance.json" for s in SCENARIOS for d in peer_runs(s)],
    output:
        csv=PEER_TABLE,
        md=report(f"{MAIN.figures}/peer.md", caption="report/peer.rst", category="Results"),
    params:
        runs=[f"{peer_label(s)}:{os.path.dirname(f)}" for s in SCENARIOS for f in run_files(s, "final_eval.csv")]
        + [f"{peer_label(s)}:{d}" for s in SCENARIOS for d in peer_runs(s)],
        sections_hash=rc.config_hash(config, rc.SECTIONS["peer-table"]),
    log:
        f"{LOGS}/peer_table.log",
    shell:
        "python -m replication peer-table --config {input.config} --run {params.runs}"
        " --out-csv {output.csv} --out-md {output.md} > {log} 2>&1"
