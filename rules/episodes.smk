# Episodes stage, per scenario: rerun recordings of the trained policies' evaluation episodes, Fig. 1 and the
# attention figure of the sample run (the first of record.seeds).


rule record:
    input:
        config=sliced_config("record"),
        model=lambda w: f"{RUNS}/{BY_RESULTS[w.results].run_hash}/{w.variant}/seed{w.seed}/model.pt",
    output:
        "{results}/recordings/{variant}_seed{seed}.rrd",
    params:
        run=lambda w, input: os.path.dirname(input.model),
        sections_hash=sections_hash("record"),
    log:
        "{results}/logs/record/{variant}_seed{seed}.log",
    shell:
        "python -m replication record --config {input.config} --run {params.run} --out {output} > {log} 2>&1"


rule episode_figure:
    input:
        config=lambda w: f"{BY_FIGURES[w.figures].results}/config/{EPISODE_FIGURES[w.stem]}.yaml",
        model=lambda w: f"{RUNS}/{BY_FIGURES[w.figures].run_hash}/attention/seed{sample_seed(BY_FIGURES[w.figures])}/model.pt",
    output:
        png=report("{figures}/{stem}.png", caption="report/episode_figure.rst", category=REPORT_FIGURES, subcategory="{figures}"),
        svg="{figures}/{stem}.svg",
        source="{figures}/{stem}.source.csv",
    params:
        command=lambda w: EPISODE_FIGURES[w.stem],
        run=lambda w, input: os.path.dirname(input.model),
        sections_hash=lambda w: rc.config_hash(BY_FIGURES[w.figures].cfg, rc.SECTIONS[EPISODE_FIGURES[w.stem]]),
    log:
        f"{LOGS}/{{figures}}/{{stem}}.log",
    shell:
        "python -m replication {params.command} --config {input.config} --run {params.run}"
        " --out-source {output.source} --out-png {output.png} --out-svg {output.svg} > {log} 2>&1"


# The recording committed under figures/ (outside `all`: .rrd bytes differ between identical runs, so the DAG
# must not rewrite a committed file on every run): two evaluation episodes of the competent scenario's attention
# run of the sample seed (the main config's when no scenario is named competent), to open without training.
SHOWCASE = next((s for s in NAMED if s.name == "competent"), MAIN)
SHOWCASE_RECORDING = f"{MAIN.figures}/showcase_attention.rrd"
SHOWCASE_EPISODES = 2


rule showcase:
    input:
        SHOWCASE_RECORDING,


rule showcase_recording:
    input:
        config=f"{SHOWCASE.results}/config/record.yaml",
        model=f"{RUNS}/{SHOWCASE.run_hash}/attention/seed{sample_seed(SHOWCASE)}/model.pt",
    output:
        SHOWCASE_RECORDING,
    params:
        run=lambda w, input: os.path.dirname(input.model),
        episodes=SHOWCASE_EPISODES,
    log:
        f"{LOGS}/showcase_recording.log",
    shell:
        "python -m replication record --config {input.config} --run {params.run} --episodes {params.episodes}"
        " --variant attention --out {output} > {log} 2>&1"
