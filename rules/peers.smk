# Peer stage: is the learner the limit? Per scenario (configuration), the imitation reference (our actor fitted
# to the scripted controller, for reference.csv), and stable-baselines3's SAC, centralised, per learner x seed;
# both on the budget of the scenario's baseline runs (their provenance). The target `peers` (not part of `all`)
# runs every peer and writes {figures}/peer.csv beside our two critics' rows; the success curves and the verdicts
# read that committed table when it is there (a param holding its hash: a new table redraws them).

from replication.contracts import PEER_LEARNERS

IMITATION_SEED = 0
PEER_TABLE = f"{MAIN.figures}/peer.csv"


wildcard_constraints:
    learner="|".join(PEER_LEARNERS),


def peer_label(s: Scenario) -> str:
    """The configuration's name in peer.csv: the main config is the literal one, a scenario goes by its name."""
    return "literal" if s is MAIN else s.name


def baseline_runs(s: Scenario) -> list[str]:
    """The scenario's baseline run folders: their mean env steps and update rounds are the peers' budget."""
    return expand(f"{RUNS}/{s.run_hash}/baseline/seed{{seed}}", seed=s.cfg["seeds"])


def peer_runs(s: Scenario) -> list[str]:
    return expand(f"{s.results}/peers/{{learner}}/seed{{seed}}", learner=PEER_LEARNERS, seed=s.cfg["seeds"])


def _committed_peer_table() -> str:
    """SHA-256 of the committed peer table, or empty without one: the rerun trigger of its readers."""
    if not os.path.isfile(PEER_TABLE):
        return ""
    with open(PEER_TABLE, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()[:16]


PEER_TABLE_HASH = _committed_peer_table()  # read once, when the DAG is built


def peer_arguments(s: Scenario) -> str:
    """``--peer TABLE --configuration NAME`` for a reader of the committed peer table, or empty without one."""
    return f"--peer {PEER_TABLE} --configuration {peer_label(s)}" if PEER_TABLE_HASH else ""


def run_config_of(w) -> str:
    """Input function: the run config (runs/<hash>/config.yaml) of the job's scenario."""
    return f"{RUNS}/{BY_RESULTS[w.results].run_hash}/config.yaml"


def budget_provenance(w) -> list[str]:
    """Input function: the provenance.json of the job's scenario's baseline runs, whose means are the budget."""
    return [f"{d}/provenance.json" for d in baseline_runs(BY_RESULTS[w.results])]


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
