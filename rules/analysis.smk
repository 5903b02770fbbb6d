# Analysis stage, per scenario: the runs aggregated into tidy tables, the learning curves (Figs. 3-4 and the
# success rate), the results table and the claims verdicts. Rules find their scenario from their output
# folder ({results} or {figures}); each reads its config from <results>/config/<command>.yaml.


rule config_slice:
    output:
        "{results}/config/{command}.yaml",
    params:
        # The rerun trigger: the file is rewritten (and its readers rerun) exactly when these sections change.
        sections_hash=lambda w: rc.config_hash(BY_RESULTS[w.results].cfg, rc.SECTIONS[w.command]),
    log:
        "{results}/logs/config/{command}.log",
    run:
        write_config(output[0], log[0], BY_RESULTS[wildcards.results].cfg, rc.SECTIONS[wildcards.command])


rule aggregate:
    input:
        episodes=lambda w: run_files(BY_RESULTS[w.results], "episodes.csv"),
        evals=lambda w: run_files(BY_RESULTS[w.results], "eval.csv"),
    output:
        episodes="{results}/episodes.parquet",
        eval="{results}/eval.parquet",
    params:
        runs=lambda w, input: [os.path.dirname(f) for f in input.episodes],
    log:
        "{results}/logs/aggregate.log",
    shell:
        "python -m replication aggregate --runs {params.runs} --episodes-out {output.episodes}"
        " --eval-out {output.eval} > {log} 2>&1"


rule reference:
    input:
        config=sliced_config("reference"),
        imitation=lambda w: f"{BY_FIGURES[w.figures].results}/imitation/final_eval.csv",
    output:
        "{figures}/reference.csv",
    params:
        sections_hash=sections_hash("reference"),
    log:
        f"{LOGS}/{{figures}}/reference.log",
    shell:
        "python -m replication reference --config {input.config} --imitation {input.imitation} --out {output}"
        " > {log} 2>&1"


rule curve:
    input:
        config=sliced_config("figure"),
        episodes=lambda w: f"{BY_FIGURES[w.figures].results}/episodes.parquet",
        reference=rules.reference.output,
    output:
        png=report("{figures}/{curve}.png", caption="report/curve.rst", category=REPORT_FIGURES, subcategory="{figures}"),
        svg="{figures}/{curve}.svg",
        source="{figures}/{curve}.source.csv",
    params:
        kind=lambda w: CURVES[w.curve],
        sections_hash=sections_hash("figure"),
        # The success curve draws the peers' held-out success from the committed peer table, when there is one.
        peer=lambda w: peer_arguments(BY_FIGURES[w.figures]) if CURVES[w.curve] == "success" else "",
        peer_table=lambda w: PEER_TABLE_HASH if CURVES[w.curve] == "success" else "",
    log:
        f"{LOGS}/{{figures}}/{{curve}}.log",
    shell:
        "python -m replication figure --config {input.config} --kind {params.kind} --episodes {input.episodes}"
        " --reference {input.reference} {params.peer} --out-source {output.source}"
        " --out-png {output.png} --out-svg {output.svg} > {log} 2>&1"


rule table:
    input:
        config=sliced_config("table"),
        episodes=lambda w: f"{BY_FIGURES[w.figures].results}/episodes.parquet",
        eval=lambda w: f"{BY_FIGURES[w.figures].results}/eval.parquet",
        reference=rules.reference.output,
        finals=lambda w: run_files(BY_FIGURES[w.figures], "final_eval.csv"),
    output:
        md=report("{figures}/table1_results.md", caption="report/table1_results.rst", category="Results", subcategory="{figures}"),
        csv="{figures}/table1_results.csv",
    params:
        runs=lambda w, input: [os.path.dirname(f) for f in input.finals],
        sections_hash=sections_hash("table"),
    log:
        f"{LOGS}/{{figures}}/table.log",
    shell:
        "python -m replication table --config {input.config} --episodes {input.episodes} --eval {input.eval}"
        " --reference {input.reference} --runs {params.runs} --out-md {output.md} --out-csv {output.csv} > {log} 2>&1"


rule claims:
    input:
        config=sliced_config("claims"),
        episodes=lambda w: f"{BY_FIGURES[w.figures].results}/episodes.parquet",
        eval=lambda w: f"{BY_FIGURES[w.figures].results}/eval.parquet",
        claims="paper/claims.yaml",
        provenance=lambda w: run_files(BY_FIGURES[w.figures], "provenance.json"),
        finals=lambda w: run_files(BY_FIGURES[w.figures], "final_eval.csv"),
        reference=rules.reference.output,
    output:
        md=report("{figures}/claims.md", caption="report/claims.rst", category="Results", subcategory="{figures}"),
        csv="{figures}/claims.csv",
    params:
        runs=lambda w, input: [os.path.dirname(f) for f in input.provenance],
        sections_hash=sections_hash("claims"),
    log:
        f"{LOGS}/{{figures}}/claims.log",
    shell:
        "python -m replication claims --config {input.config} --episodes {input.episodes} --eval {input.eval}"
        " --claims {input.claims} --runs {params.runs} --reference {input.reference} --out-md {output.md} --out-csv {output.csv} > {log} 2>&1"


rule diagnostics_figure:
    input:
        config=sliced_config("diagnostics-figure"),
        diagnostics=lambda w: run_files(BY_FIGURES[w.figures], "diagnostics.csv"),
    output:
        png=report("{figures}/diagnostics.png", caption="report/diagnostics.rst", category=REPORT_FIGURES, subcategory="{figures}"),
        svg="{figures}/diagnostics.svg",
        source="{figures}/diagnostics.source.csv",
    params:
        runs=lambda w, input: [os.path.dirname(f) for f in input.diagnostics],
        sections_hash=sections_hash("diagnostics-figure"),
    log:
        f"{LOGS}/{{figures}}/diagnostics.log",
    shell:
        "python -m replication diagnostics-figure --config {input.config} --runs {params.runs}"
        " --out-source {output.source} --out-png {output.png} --out-svg {output.svg} > {log} 2>&1"


rule departures:
    input:
        config=sliced_config("departures"),
        spec=SPEC,
    output:
        md=report("{figures}/departures.md", caption="report/departures.rst", category="Results", subcategory="{figures}"),
        csv="{figures}/departures.csv",
    params:
        sections_hash=sections_hash("departures"),
    log:
        f"{LOGS}/{{figures}}/departures.log",
    shell:
        "python -m replication departures --config {input.config} --spec {input.spec}"
        " --out-md {output.md} --out-csv {output.csv} > {log} 2>&1"
