# Comparison stage: with scenarios named in `scenarios`, one summary of all of them in the main figures
# folder: a screening (`study: screening`: summary.csv, summary.md, and summary_success.png and .svg, the
# scenarios ranked by final held-out success beside the reference levels; soft_return.csv and .md, and
# straight_overlap.csv and .md, on request) or a team-size study (`study: team_size`: the main config and every
# scenario are teams of N UAVs: summary.csv and .md per N, effect_vs_n.csv, success_vs_n.png and .svg); with
# `regimes`, the claims' verdicts of several committed figure folders side by side (verdicts.md, verdicts.csv, and
# the forest plot verdicts.png and .svg).


if config["study"] == "screening":

    localrules:
        summary,

    rule summary:
        input:
            config=f"{MAIN.results}/config/summary.yaml",
            reference=f"{MAIN.figures}/reference.csv",
            run_configs=[f"{RUNS}/{s.run_hash}/config.yaml" for s in NAMED],
            episodes=[f"{s.results}/episodes.parquet" for s in NAMED],
            finals=[f for s in NAMED for f in run_files(s, "final_eval.csv")],
            provenance=[f for s in NAMED for f in run_files(s, "provenance.json")],
        output:
            csv=f"{MAIN.figures}/summary.csv",
            md=report(f"{MAIN.figures}/summary.md", caption="report/summary.rst", category="Screening"),
            png=report(f"{MAIN.figures}/summary_success.png", caption="report/summary.rst", category="Screening"),
            svg=f"{MAIN.figures}/summary_success.svg",
            source=f"{MAIN.figures}/summary_success.source.csv",
        params:
            scenarios=[f"{s.name}:{RUNS}/{s.run_hash}/config.yaml:{s.results}/episodes.parquet" for s in NAMED],
            runs=[f"{s.name}:{os.path.dirname(f)}" for s in NAMED for f in run_files(s, "final_eval.csv")],
            sections_hash=rc.config_hash(config, rc.SECTIONS["summary"]),
            # Scenarios that depart from the paper, with the keys they change: the summary marks their rows.
            departures=" ".join(f"--departures {s.name}={','.join(sorted(s.cfg['departures']))}" for s in NAMED if s.cfg["departures"]),
        log:
            f"{LOGS}/summary.log",
        shell:
            "python -m replication summary --config {input.config} --reference {input.reference}"
            " --scenario {params.scenarios} --run {params.runs} {params.departures}"
            " --out-csv {output.csv} --out-md {output.md} --out-source {output.source}"
            " --out-png {output.png} --out-svg {output.svg}"
            " > {log} 2>&1"

    # What `all` and `scenarios` ask of a screening with named scenarios (summary_targets).
    STUDY_SUMMARY = list(rules.summary.output)

    # Each critic-free control (CONTROLS) beside the scenario it controls: what the critic teaches, paired by seed.
    ADDS_PAIRS = sorted(CONTROLS, key=lambda pair: adds_name(pair[0]))

    rule critic_adds:
        input:
            config=f"{MAIN.results}/config/critic-adds.yaml",
            finals=[f for pair in ADDS_PAIRS for s in pair for f in run_files(s, "final_eval.csv")],
        output:
            csv=f"{MAIN.figures}/critic_adds.csv",
            md=f"{MAIN.figures}/critic_adds.md",
            png=f"{MAIN.figures}/critic_adds.png",
            svg=f"{MAIN.figures}/critic_adds.svg",
        params:
            runs=[f"{adds_name(s)}:{os.path.dirname(f)}" for pair in ADDS_PAIRS for s in pair for f in run_files(s, "final_eval.csv")],
            controls=" ".join(f"--control {adds_name(c)}={adds_name(twin)}" for c, twin in ADDS_PAIRS),
            sections_hash=rc.config_hash(config, rc.SECTIONS["critic-adds"]),
        log:
            f"{LOGS}/critic_adds.log",
        shell:
            "python -m replication critic-adds --config {input.config} --run {params.runs} {params.controls}"
            " --out-csv {output.csv} --out-md {output.md} --out-png {output.png} --out-svg {output.svg} > {log} 2>&1"

    STUDY_SUMMARY += list(rules.critic_adds.output) if CONTROLS else []

    # Asked for by its file, not part of `scenarios`: every scenario's policies under SAC's own objective, beside the
    # scripted controller flown as the first demonstrating scenario's demonstrations are (issue 28's diagnosis).
    DEMONSTRATING = [s for s in NAMED if s.cfg["train"].get("demonstrations", 0)]

    rule soft_return:
        input:
            run_configs=[f"{RUNS}/{s.run_hash}/config.yaml" for s in NAMED],
            models=[f for s in NAMED for f in run_files(s, "model.pt")],
        output:
            csv=f"{MAIN.figures}/soft_return.csv",
            md=f"{MAIN.figures}/soft_return.md",
        params:
            policies=" ".join(
                f"--policy {s.name}/{variant}/seed{seed}:{RUNS}/{s.run_hash}/config.yaml:"
                f"{RUNS}/{s.run_hash}/{variant}/seed{seed}/model.pt"
                for s in NAMED
                for variant in s.cfg["variants"]
                for seed in s.cfg["seeds"]
            ),
            demonstrated=f"--demonstrated {RUNS}/{DEMONSTRATING[0].run_hash}/config.yaml" if DEMONSTRATING else "",
        log:
            f"{LOGS}/soft_return.log",
        shell:
            "python -m replication soft-return {params.policies} {params.demonstrated}"
            " --out-csv {output.csv} --out-md {output.md} > {log} 2>&1"

    # Asked for by its file too: where each run's final policy flies against `straight`, layout by layout (issue 28:
    # do the critic-taught policies get around obstacles, or fly the straight line?).
    rule straight_overlap:
        input:
            run_configs=[f"{RUNS}/{s.run_hash}/config.yaml" for s in NAMED],
            finals=[f for s in NAMED for f in run_files(s, "final_eval.csv")],
        output:
            csv=f"{MAIN.figures}/straight_overlap.csv",
            md=f"{MAIN.figures}/straight_overlap.md",
        params:
            scenarios=[f"{s.name}:{RUNS}/{s.run_hash}/config.yaml" for s in NAMED],
            runs=[f"{s.name}:{os.path.dirname(f)}" for s in NAMED for f in run_files(s, "final_eval.csv")],
        log:
            f"{LOGS}/straight_overlap.log",
        shell:
            "python -m replication straight-overlap --scenario {params.scenarios} --run {params.runs}"
            " --out-csv {output.csv} --out-md {output.md} > {log} 2>&1"

else:

    localrules:
        team_size,

    rule team_size:
        input:
            config=f"{MAIN.results}/config/team-size.yaml",
            run_configs=[f"{RUNS}/{s.run_hash}/config.yaml" for s in SCENARIOS],
            references=[f"{s.figures}/reference.csv" for s in SCENARIOS],
            finals=[f for s in SCENARIOS for f in run_files(s, "final_eval.csv")],
            provenance=[f for s in SCENARIOS for f in run_files(s, "provenance.json")],
        output:
            csv=f"{MAIN.figures}/summary.csv",
            md=report(f"{MAIN.figures}/summary.md", caption="report/team_size.rst", category="Team size"),
            effects=f"{MAIN.figures}/effect_vs_n.csv",
            png=report(f"{MAIN.figures}/success_vs_n.png", caption="report/team_size.rst", category="Team size"),
            svg=f"{MAIN.figures}/success_vs_n.svg",
            source=f"{MAIN.figures}/success_vs_n.source.csv",
        params:
            teams=[f"{s.cfg['env']['n_uavs']}:{RUNS}/{s.run_hash}/config.yaml:{s.figures}/reference.csv" for s in SCENARIOS],
            runs=[f"{s.cfg['env']['n_uavs']}:{os.path.dirname(f)}" for s in SCENARIOS for f in run_files(s, "final_eval.csv")],
            sections_hash=rc.config_hash(config, rc.SECTIONS["team-size"]),
        log:
            f"{LOGS}/team_size.log",
        shell:
            "python -m replication team-size --config {input.config} --team {params.teams} --run {params.runs}"
            " --out-csv {output.csv} --out-md {output.md} --out-effects {output.effects}"
            " --out-source {output.source} --out-png {output.png} --out-svg {output.svg} > {log} 2>&1"

    STUDY_SUMMARY = list(rules.team_size.output)  # what `all` and `scenarios` ask of a team-size study


rule verdicts:
    input:
        claims=[f"{r['figures']}/claims.csv" for r in config["regimes"]],
        tables=[f"{r['figures']}/table1_results.csv" for r in config["regimes"]],
        references=[f"{r['figures']}/reference.csv" for r in config["regimes"]],
        departures=[departures_file(r["figures"]) for r in config["regimes"] if departures_file(r["figures"])],
        replicates=[f"{folder}/claims.csv" for r in config["regimes"] for folder in r.get("replicates", [])],
    output:
        md=report(f"{MAIN.figures}/verdicts.md", caption="report/verdicts.rst", category="Results"),
        csv=f"{MAIN.figures}/verdicts.csv",
        png=report(f"{MAIN.figures}/verdicts.png", caption="report/verdicts.rst", category="Results"),
        svg=f"{MAIN.figures}/verdicts.svg",
    params:
        regimes=[":".join([r["name"], r["figures"], r.get("configuration", "")]).rstrip(":") for r in config["regimes"]],
        replicates=" ".join(f"--replicate {r['name']}:{f}" for r in config["regimes"] for f in r.get("replicates", [])),
        peer=f"--peer {PEER_TABLE}" if PEER_TABLE_HASH else "",
        peer_table=PEER_TABLE_HASH,
    log:
        f"{LOGS}/verdicts.log",
    shell:
        "python -m replication verdicts --regime {params.regimes} {params.replicates} {params.peer}"
        " --out-md {output.md} --out-csv {output.csv} --out-png {output.png} --out-svg {output.svg} > {log} 2>&1"
