# Configuration, scenarios and paths shared by every stage.
#
# A *scenario* is one merged configuration with its own `results` and `figures` folders: the main one
# (config.yaml and every --configfile) plus one per name in `scenarios` (paper/scenarios/NAME.yaml merged
# over the main one). Rules find their scenario from the folder of their output; training runs live
# under `runs/<hash>/`, named by the hash of the sections that shape their bytes, so scenarios and
# overlays that share those sections share the runs.
#
# Rerun triggers: a job reads its config from a file holding exactly the sections it reads
# (`replication.config.SECTIONS`): `runs/<hash>/config.yaml` for validation and training, and
# `<results>/config/<command>.yaml` for the rest. Each such file is rewritten only when its sections
# change, so a change reruns exactly the jobs that read it, in one invocation. No input is ancient().

import hashlib
import json
import os
import re
from dataclasses import dataclass

from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

import replication.config as rc
import replication.checks.validate_env as rv
import replication.spec as rs
from replication.contracts import PEER_LEARNERS
from replication.outputs import write_text

SPEC = "paper/spec.yaml"
SPEC_ENTRIES = rs.load_spec(SPEC)
# file stem -> --kind; replication.analysis.curves.FIGURE_STEMS (not imported: matplotlib would slow every parse)
CURVES = {"fig3_reward": "reward", "fig4_steps": "steps", "success_rate": "success"}
EPISODE_FIGURES = {"fig1_episode": "episode-figure", "attention_weights": "attention-figure"}  # stem -> command
SLICED = [c for c in rc.SECTIONS if rc.SECTIONS[c] != rc.RUN_SECTIONS]  # commands fed a <results>/config/ file
REPORT_FIGURES = "Figures"


@dataclass(frozen=True)
class Scenario:
    """One merged configuration of this invocation and where its outputs go."""

    name: str  # "main" for config.yaml + --configfile overlays
    cfg: dict
    results: str
    figures: str
    run_hash: str  # names its runs' folder: rc.config_hash of the run sections


def _fail_on_paper_mismatches(scenario_name: str, cfg: dict) -> None:
    """Stop before any job when a paper value differs and is not listed under `departures` (resizable sizes
    pass where allow_resized is set), or when `departures` names a key that is not a changed paper value."""
    judged = rv.judge(SPEC_ENTRIES, cfg, cfg.get("departures", {}), cfg["allow_resized"])
    refused, problems = judged.refused, judged.problems
    if refused or problems:
        lines = "\n  ".join([*problems, *map(str, refused)])
        what = f"{len(refused)} value(s) differ from the paper" + (" and departures are wrong" if problems else "")
        raise WorkflowError(f"scenario {scenario_name}: {what}:\n  {lines}")


def run_departures(cfg: dict) -> list[str]:
    """The keys of a config's `departures` in the run sections, sorted: what its runs' validate-env excuses."""
    return sorted(k for k in cfg.get("departures", {}) if k.split(".")[0].split("[")[0] in rc.RUN_SECTIONS)


def _scenario(name: str, cfg: dict) -> Scenario:
    _fail_on_paper_mismatches(name, cfg)
    return Scenario(name, cfg, cfg["results"], cfg["figures"], rc.config_hash(cfg))


def _overlay_scenario(name: str, main: dict) -> Scenario:
    """paper/scenarios/NAME.yaml over the main config (rc.scenario_config); its folders <results>/NAME, <figures>/NAME."""
    try:
        cfg = rc.scenario_config(main, name)
    except rc.ConfigError as exc:
        raise WorkflowError(str(exc))
    return _scenario(name, cfg)


def _unique(scenarios: list[Scenario], folder: str) -> dict[str, Scenario]:
    by_folder = {}
    for s in scenarios:
        other = by_folder.setdefault(getattr(s, folder), s)
        if other is not s:
            raise WorkflowError(f"scenarios {other.name} and {s.name} both write to {folder} {getattr(s, folder)}")
    return by_folder


# config.yaml first, then every --configfile, in order: the same merge snakemake did, then (rc.load) each file's
# `extends:` base put under it. The jobs read config files, so a --config KEY=VALUE override could not reach them.
CONFIG_FILES = ["config.yaml", *[str(f) for f in workflow.overwrite_configfiles]]
if rc.merged_as_written(CONFIG_FILES) != config:
    raise WorkflowError(
        "--config KEY=VALUE overrides cannot reach the jobs: put them in a YAML file and pass --configfile FILE"
    )
try:  # one line per problem, naming the key, the value and what was expected; then snakemake's own check
    resolved = rc.load(CONFIG_FILES)
except rc.ConfigError as exc:
    raise WorkflowError(str(exc))
config.clear()
config.update(resolved)
validate(config, str(rc.schema_path()))

RUNS = config["runs"]
MAIN = _scenario("main", config)
NAMED = [_overlay_scenario(name, config) for name in config["scenarios"]]
SCENARIOS = [MAIN, *NAMED]
BY_RESULTS = _unique(SCENARIOS, "results")
BY_FIGURES = _unique(SCENARIOS, "figures")
RUN_CONFIGS = {s.run_hash: s.cfg for s in SCENARIOS}
VARIANTS = sorted({v for s in SCENARIOS for v in s.cfg["variants"]})
RUN = f"{RUNS}/{{hash}}/{{variant}}/seed{{seed}}"  # one training run's folder
LOGS = f"{MAIN.results}/logs"  # logs of the rules that write into a figures folder (committed: no logs there)


wildcard_constraints:
    results="|".join(map(re.escape, BY_RESULTS)),
    figures="|".join(map(re.escape, BY_FIGURES)),
    hash=r"[0-9a-f]{16}",
    variant="|".join(VARIANTS),
    seed=r"\d+",
    curve="|".join(CURVES),
    stem="|".join(EPISODE_FIGURES),
    command="|".join(SLICED),


def _with_q_term(cfg: dict) -> dict:
    """The run sections of ``cfg`` with ``sac.critic_free_actor`` left out: a control's and its twin's are equal."""
    sections = {k: cfg[k] for k in rc.RUN_SECTIONS}
    return {**sections, "sac": {k: v for k, v in cfg["sac"].items() if k != "critic_free_actor"}}


def critic_free_controls(scenarios: list[Scenario]) -> list[tuple[Scenario, Scenario]]:
    """(control, its twin) for each scenario with ``sac.critic_free_actor: true``: the first of ``scenarios`` (the
    main config among them) whose runs are the same but for the actor's Q term. A control without one stops the DAG."""
    controls = []
    for control in (s for s in scenarios if s.cfg["sac"].get("critic_free_actor")):
        twins = [
            s
            for s in scenarios
            if not s.cfg["sac"].get("critic_free_actor") and _with_q_term(s.cfg) == _with_q_term(control.cfg)
        ]
        if not twins:
            raise WorkflowError(
                f"scenario {control.name}: a critic-free control (sac.critic_free_actor: true), but no scenario "
                "here trains the same runs with the actor's Q term; add that scenario to `scenarios`"
            )
        controls.append((control, twins[0]))
    return controls


def adds_name(s: Scenario) -> str:
    """A scenario's name in critic_adds: the main config is named after its figures folder (learned, ...)."""
    return os.path.basename(s.figures) if s is MAIN else s.name


def run_files(s: Scenario, name: str) -> list[str]:
    """``name`` (episodes.csv, ...) of every (variant, seed) run of a scenario."""
    return expand(f"{RUNS}/{s.run_hash}/{{variant}}/seed{{seed}}/{name}", variant=s.cfg["variants"], seed=s.cfg["seeds"])


def sample_seed(s: Scenario) -> int:
    """The training seed drawn in Fig. 1 and the attention figure."""
    return (s.cfg["record"]["seeds"] or s.cfg["seeds"])[0]


def targets(s: Scenario) -> list[str]:
    """Every final output of a scenario."""
    cfg, results, figures = s.cfg, s.results, s.figures
    files = expand(f"{figures}/{{curve}}.{{ext}}", curve=CURVES, ext=["png", "svg", "source.csv"])
    files += expand(f"{figures}/{{name}}.{{ext}}", name=["table1_results", "claims"], ext=["md", "csv"])
    files += [f"{figures}/reference.csv", *expand(f"{figures}/diagnostics.{{ext}}", ext=["png", "svg", "source.csv"])]
    files += expand(
        f"{results}/recordings/{{variant}}_seed{{seed}}.rrd", variant=cfg["variants"], seed=cfg["record"]["seeds"]
    )
    if "attention" in cfg["variants"]:
        files += expand(f"{figures}/{{stem}}.{{ext}}", stem=EPISODE_FIGURES, ext=["png", "svg", "source.csv"])
    if cfg["departures"]:
        files += [f"{figures}/departures.{ext}" for ext in ("md", "csv")]
    return [f"{RUNS}/{s.run_hash}/env_spec.json", *files]


def departures_file(figures: str) -> str | None:
    """A figures folder's departures.csv, where the scenario writing it here departs or a committed one is there."""
    path = f"{figures}/departures.csv"
    scenario = BY_FIGURES.get(figures)
    if scenario is not None:
        return path if scenario.cfg["departures"] else None
    return path if os.path.exists(path) else None


def write_config(path: str, log: str, cfg: dict, sections) -> None:
    """Write a job's config file (``sections`` of ``cfg``) and a log line saying what it holds."""
    write_text(path, rc.config_slice(cfg, sections))
    write_text(log, f"{path}: sections {', '.join(sections)}\n")


def summary_targets(wildcards=None) -> list[str]:
    """Input function of `all` and `scenarios`: the study's summary of the named scenarios (its kind's outputs,
    STUDY_SUMMARY, set beside its rule in rules/screening.smk) and the verdicts across regimes, each only when
    asked for. A function, so that it reads STUDY_SUMMARY once every rule is defined."""
    files = list(STUDY_SUMMARY) if NAMED else []
    if config["regimes"]:
        files += [f"{MAIN.figures}/verdicts.{ext}" for ext in ("md", "csv", "png", "svg")]
    return files


def scenario_of(wildcards) -> Scenario:
    """The scenario a job belongs to, from the results or figures folder of its output."""
    if "results" in wildcards.keys():
        return BY_RESULTS[wildcards.results]
    return BY_FIGURES[wildcards.figures]


def sliced_config(command: str):
    """Input function: the <results>/config/<command>.yaml file of the job's scenario."""
    return lambda w: f"{scenario_of(w).results}/config/{command}.yaml"


def judged_config(cfg: dict) -> dict:
    """``cfg`` with the env its held-out test is judged in (paper/spec.yaml's training-scoped values put back)."""
    return {**cfg, "env": rs.judged(cfg["env"], SPEC_ENTRIES)}


def run_spec_hash(cfg: dict) -> str:
    """Hash of the spec entries that bear on one run (rv.applying: the required ones and the optional ones it sets),
    without their scope: the scope acts on a run only through its judged env (run_spec_entries)."""
    entries = rv.applying(rv.within(rs.without_scope(SPEC_ENTRIES), dict.fromkeys(rc.RUN_SECTIONS)), cfg)
    return hashlib.sha256(json.dumps(entries, sort_keys=True).encode()).hexdigest()[:16]


def run_spec_entries(wildcards) -> str:
    """Param function of validate_env: the run's spec hash, plus the judged env's hash where it is not the run's own
    env (a training-scoped departure), so that a change of what the test puts back reruns exactly those runs."""
    cfg = RUN_CONFIGS[wildcards.hash]
    if judged_config(cfg) == cfg:
        return run_spec_hash(cfg)
    return f"{run_spec_hash(cfg)} judged {rc.config_hash(judged_config(cfg), ['env'])}"


def sections_hash(command: str):
    """Param function: the hash of the config sections ``command`` reads (the job's rerun trigger), its env the
    judged one: the same as the config's own wherever the configuration departs on no training-scoped value."""
    return lambda w: rc.config_hash(judged_config(scenario_of(w).cfg), rc.SECTIONS[command])


# A screening's critic-free controls and the scenarios (or the main config) they are the controls of.
CONTROLS = critic_free_controls([*NAMED, MAIN]) if config["study"] == "screening" else []


# The peer stage's names and input functions (rules/peers.smk).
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
