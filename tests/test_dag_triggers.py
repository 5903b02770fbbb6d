"""Rerun triggers of the real smoke DAG: a config change reruns exactly the jobs that read it, in one invocation;
runs are shared by every overlay and scenario whose run sections are equal."""

import shutil
from pathlib import Path

import pandas as pd
import pytest
import yaml
from conftest import snakemake, why_bytes_cannot_match

from replication import config
from replication.analysis import forest
from replication.analysis import verdicts as verdicts_module

SMOKE = ("--configfile", "tests/smoke.yaml")
AFTER_RUNS = {  # everything fed by the runs
    "aggregate",
    "curve",
    "table",
    "claims",
    "record",
    "episode_figure",
    "final_eval",
    "diagnostics_figure",
}
# New runs also refit the imitation reference (its budget is the baseline runs'), so reference.csv is rewritten.
RETRAIN = {"run_config", "validate_env", "train", "imitation", "reference", *AFTER_RUNS}


def planned(repo: Path, *configfiles: str, target: str | None = None) -> dict[str, int]:
    """{rule: job count} of a dry run on the smoke config plus ``configfiles`` (``all`` left out)."""
    args = ["-n", *([target] if target else []), *SMOKE, *configfiles]  # --configfile takes every word after it
    return job_counts(snakemake(repo, *args).stdout)


def job_counts(out: str) -> dict[str, int]:
    """{rule: job count} of a dry run's output (``all`` left out)."""
    if "Nothing to be done" in out:
        return {}
    table = out.split("Job stats:", 1)[1].split("total", 1)[0]
    counts = dict(line.split() for line in table.splitlines()[3:] if line.strip())
    return {rule: int(n) for rule, n in counts.items() if rule != "all"}


def overlay(repo: Path, name: str, text: str) -> str:
    (repo / name).write_text(text)
    return name


def write_scenarios(repo: Path, **scenarios: str) -> None:
    """paper/scenarios/NAME.yaml in ``repo`` for each NAME=text."""
    folder = repo / "paper" / "scenarios"
    folder.mkdir(exist_ok=True)
    for name, text in scenarios.items():
        (folder / f"{name}.yaml").write_text(text)


@pytest.fixture
def done_dag(smoke_dag, tmp_path):
    """A private copy of the completed smoke DAG (outputs, checkpoints and snakemake's metadata), free to change."""
    repo = tmp_path / "repo"
    shutil.copytree(smoke_dag, repo, symlinks=True)
    return repo


# Two scenarios that share the smoke runs (another bootstrap, another stats seed) and two regimes over them:
# tight_stats' claims stand in for a replicate of the smoke regime (the same runs, another bootstrap).
SCREENED = {"tight_stats": "stats: {bootstrap_samples: 100}\n", "other_seed": "stats: {seed: 54321}\n"}
SCREENING = (
    "scenarios: [tight_stats, other_seed]\n"
    "regimes:\n  - {name: smoke, figures: results/smoke/figures, replicates: [results/smoke/figures/tight_stats]}\n"
    "  - {name: tight_stats, figures: results/smoke/figures/tight_stats}\n"
)
SUMMARY = [f"results/smoke/figures/summary{name}" for name in (".csv", ".md", "_success.png", "_success.svg")]
VERDICTS = [f"results/smoke/figures/verdicts.{ext}" for ext in ("md", "csv", "png", "svg")]


@pytest.mark.slow
@pytest.mark.parametrize(
    ("section", "text", "expected", "slices"),
    [
        # claims, record, both episode figures and the reference controllers read env
        ("env", "env: {reward: {v_opt: 21}}", RETRAIN, 5),
        ("sac", "sac: {batch_size: 16}", RETRAIN, 1),  # claims reads sac (training FLOPs)
        ("exploration", "exploration: {action_bias: [0.5, 0.1]}", RETRAIN, 1),
        ("train", "train: {eval_episodes: 3}", RETRAIN, 2),  # table and reference read train
        (
            "seeds",
            "seeds: [0]\nrecord: {seeds: [0]}",
            # the imitation's budget is the mean of the listed seeds' baseline runs, and reference.csv holds it
            {"aggregate", "curve", "table", "claims", "diagnostics_figure", "imitation", "reference"},
            0,
        ),
        ("stats", "stats: {bootstrap_samples: 100}", {"curve", "table", "claims", "diagnostics_figure"}, 4),
        ("record", "record: {episodes: 1}", {"record"}, 1),
    ],
)
def test_a_one_key_overlay_plans_exactly_the_rules_that_read_it(smoke_dag, section, text, expected, slices):
    plan = planned(smoke_dag, overlay(smoke_dag, f"{section}_overlay.yaml", text))
    assert set(plan) - {"config_slice"} == expected
    assert plan.get("config_slice", 0) == slices
    if "train" in expected:
        assert plan["train"] == 4, "a changed run section retrains every run, in the same invocation"


def test_a_forced_aggregate_writes_the_same_bytes_where_no_fingerprint_holds_them(done_dag):
    """That a finished DAG has nothing to do is test_the_peer_and_showcase_targets_stay_outside_all's first check."""
    if why_bytes_cannot_match() is None:
        pytest.skip(
            "this machine is expected to give the committed fingerprint, which holds the bytes of episodes.parquet "
            "and every figure: test_fingerprint checks them against another machine's, which a rerun here repeats"
        )
    smoke = done_dag / "results" / "smoke"
    outputs = [smoke / "episodes.parquet", *sorted((smoke / "figures").glob("*.*"))]
    before = {path: path.read_bytes() for path in outputs}
    snakemake(done_dag, "-j2", *SMOKE, "--forcerun", "aggregate")  # and everything downstream of it
    changed = [str(path.relative_to(smoke)) for path in outputs if path.read_bytes() != before[path]]
    assert changed == [], "a rerun of the cheap rules changed these bytes"


@pytest.mark.slow
def test_a_stats_change_rewrites_the_table_and_retrains_nothing(done_dag):
    smoke = done_dag / "results" / "smoke"
    runs = {p: p.stat().st_mtime_ns for p in (smoke / "runs").rglob("episodes.csv")}
    table = (smoke / "figures" / "table1_results.md").read_bytes()
    changed = overlay(done_dag, "stats.yaml", "stats: {bootstrap_samples: 150}")
    result = snakemake(done_dag, "-j2", *SMOKE, changed)
    log = result.stdout + result.stderr
    assert "rule train:" not in log and "localrule table:" in log
    assert {p: p.stat().st_mtime_ns for p in runs} == runs
    assert (smoke / "figures" / "table1_results.md").read_bytes() != table
    assert planned(done_dag, changed) == {}, "one invocation brings every output up to date"


@pytest.mark.slow
def test_a_spec_scope_reruns_exactly_the_runs_whose_judged_env_it_changes(done_dag):
    """A spec entry's scope reaches a run only through its judged env: the main runs depart on nothing and stay done
    (so declaring the field retrained none of the runs that existed); a run departing on the key reruns."""
    write_scenarios(
        done_dag,
        dearer="env: {reward: {collision_penalty: 600}}\nvariants: [baseline]\nseeds: [0]\nrecord: {seeds: [0]}\n"
        "departures: {env.reward.collision_penalty: a dearer crash}\n",
    )
    dearer = overlay(done_dag, "dearer.yaml", "scenarios: [dearer]")
    merged = config.load([done_dag / f for f in ("config.yaml", "tests/smoke.yaml", "paper/scenarios/dearer.yaml")])
    run = f"results/smoke/runs/{config.config_hash(merged)}/baseline/seed0/model.pt"
    snakemake(done_dag, "-j2", run, *SMOKE, dearer)  # its one run only (targets first: --configfile takes the rest)
    assert planned(done_dag, dearer, target=run) == {}
    spec_file = done_dag / "paper" / "spec.yaml"
    spec = yaml.safe_load(spec_file.read_text())
    everything_world = {k: {**e, "scope": "world"} for k, e in spec.items()}
    spec_file.write_text(yaml.safe_dump(everything_world, allow_unicode=True))
    assert planned(done_dag) == {}, "the main runs depart on no training-scoped value"
    assert planned(done_dag, dearer, target=run) == {"validate_env": 1, "train": 1}, "the dearer run: judged otherwise"


@pytest.mark.slow
def test_a_new_optional_spec_entry_that_no_run_sets_retrains_nothing(done_dag):
    """A run's trigger covers the spec entries that bear on it (the required ones and the optional ones it sets)."""
    spec_file = done_dag / "paper" / "spec.yaml"
    entry = 'sac.a_new_knob: {value: 0, section: "§4.1", scope: training, note: "new", optional: true}\n'
    spec_file.write_text(spec_file.read_text() + entry)
    assert planned(done_dag) == {}


@pytest.mark.slow
def test_a_sac_change_retrains_every_run_in_one_invocation_beside_the_old_ones(done_dag):
    smoke = done_dag / "results" / "smoke"
    (old,) = (smoke / "runs").iterdir()
    before = {p: p.read_bytes() for p in old.rglob("*.csv")}
    # Seed 0 alone: both critics' runs retrain in the one invocation (the dry-run test plans all 4 of two seeds).
    changed = overlay(done_dag, "sac.yaml", "sac: {batch_size: 16}\nseeds: [0]\n")
    # The runs and their aggregate are what a real rerun of a run section writes; the rules after them are the
    # stats test's (a real rerun to a fixed point) and the dry-run test's (all planned in one invocation).
    snakemake(done_dag, "-j2", "results/smoke/episodes.parquet", *SMOKE, changed)
    merged = config.load([done_dag / "config.yaml", done_dag / "tests" / "smoke.yaml", done_dag / changed])
    new = smoke / "runs" / config.config_hash(merged)
    assert sorted(p.parent.parent.name for p in new.glob("*/seed*/episodes.csv")) == ["attention", "baseline"]
    assert {p: p.read_bytes() for p in old.rglob("*.csv")} == before, "a run of another config is never touched"
    episodes = pd.read_parquet(smoke / "episodes.parquet")
    new_rows = pd.read_csv(new / "baseline" / "seed0" / "episodes.csv")
    assert episodes.query("variant == 'baseline' and seed == 0")["return"].tolist() == new_rows["return"].tolist()
    assert set(planned(done_dag, changed)) & {"run_config", "validate_env", "train"} == set(), "the runs are done"


@pytest.mark.slow
def test_an_overlay_that_adds_seeds_trains_only_the_new_ones(smoke_dag):
    more = overlay(
        smoke_dag,
        "more_seeds.yaml",
        "results: results/smoke/three\nfigures: results/smoke/three/figures\nseeds: [0, 1, 2]\n",
    )
    plan = planned(smoke_dag, more)
    assert plan["train"] == 2, "seeds 0 and 1 are shared with the smoke runs; only seed 2 trains (both variants)"
    assert "validate_env" not in plan and "run_config" not in plan


@pytest.mark.slow
def test_scenarios_run_beside_the_main_config_and_share_its_runs(done_dag):
    write_scenarios(done_dag, tight_stats="stats: {bootstrap_samples: 100}\n", cruise="env: {reward: {v_opt: 22}}\n")
    listing = overlay(done_dag, "with_scenarios.yaml", "scenarios: [tight_stats, cruise]\n")
    plan = planned(done_dag, listing, target="scenarios")
    assert plan["train"] == 4, "only cruise changes a run section; tight_stats reuses the smoke runs"
    assert plan["aggregate"] == 2 and plan["table"] == 2 and plan["curve"] == 6 and plan["summary"] == 1
    out = snakemake(done_dag, "-n", "scenarios", *SMOKE, listing).stdout
    assert "results/smoke/figures/tight_stats/table1_results.md" in out
    assert "results/smoke/figures/cruise/claims.md" in out
    assert "results/smoke/figures/summary.csv" in out, "the screening summary of the named scenarios"


def test_a_screening_writes_a_summary_row_per_scenario_and_critic_and_two_regimes_verdicts_to_the_byte(done_dag):
    """SCREENED in one invocation (the summary and the verdicts), then both rules forced again: the same bytes. One
    test, since both read the same scenario jobs (two tests on two xdist workers would leave one waiting idle)."""
    write_scenarios(done_dag, **SCREENED)
    listing = overlay(done_dag, "screening.yaml", SCREENING)
    # targets first: --configfile takes the rest
    log = snakemake(done_dag, "-j2", *SUMMARY, *VERDICTS, *SMOKE, listing)
    assert "rule train:" not in log.stdout + log.stderr, "both scenarios share the smoke runs"
    first = {name: (done_dag / name).read_bytes() for name in [*SUMMARY, *VERDICTS]}
    figures = done_dag / "results/smoke/figures"

    summary = pd.read_csv(figures / "summary.csv")
    smoke = config.load([done_dag / "config.yaml", done_dag / "tests/smoke.yaml"])
    rows = sorted(zip(summary["scenario"], summary["variant"], strict=True))
    assert rows == sorted((s, v) for s in SCREENED for v in smoke["variants"])
    assert (summary["n_seeds"] == len(smoke["seeds"])).all() and summary["eval_success_rate"].between(0, 1).all()
    assert (figures / "summary_success.png").stat().st_size > 10_000

    # tight_stats' claims stand in for a replicate of the smoke regime and for a second regime beside it.
    long = pd.read_csv(figures / "verdicts.csv")
    claims = pd.read_csv(figures / "claims.csv")
    assert list(dict.fromkeys(long["regime"])) == ["smoke", "tight_stats"]
    assert len(long) == 2 * (len(claims) + 1) and long["claim"].iloc[0] == "heldout_success"
    main = long[long["regime"] == "smoke"].set_index("claim")
    assert (main.loc[claims["id"], "verdict"].to_numpy() == claims["verdict"].to_numpy()).all()
    markdown = (figures / "verdicts.md").read_text()
    assert "| claim | smoke | tight_stats |" in markdown
    replicated = long[long["regime"] == "smoke"].iloc[1:]
    assert set(replicated["held"]) <= {"yes", "no"} and (replicated["replicates"] == 1).all()
    assert long[long["regime"] == "tight_stats"]["held"].isna().all()
    held, moved = verdicts_module.held_counts(long)
    assert f"**{held} held** in every replicate and **{moved} moved**" in markdown
    # The forest plot's data: one row per claim, one interval per regime, every claim in one of the kinds.
    plotted = forest.rows(long)
    assert sorted(plotted["claim"].unique()) == sorted(claims["id"])
    assert all(list(g) == ["smoke", "tight_stats"] for _, g in plotted.groupby("claim", sort=False)["regime"])
    assert plotted[["prob_claimed", "prob_low", "prob_high"]].stack().between(0, 1).all()
    assert set(plotted["kind"]) <= set(forest.KINDS)
    assert (figures / "verdicts.png").stat().st_size > 10_000

    snakemake(done_dag, "-j2", *SUMMARY, *VERDICTS, *SMOKE, listing, "--forcerun", "summary", "verdicts")
    forced = {name: (done_dag / name).read_bytes() for name in [*SUMMARY, *VERDICTS]}
    assert forced == first, "a forced rerun writes the summary's chart and the forest plot to the byte"


def test_the_soft_return_of_every_screened_policy_is_written_on_request_only(done_dag):
    # One scenario sharing the smoke runs: each policy is 100 held-out rollouts, the test's whole cost, so one seed's
    # two (a policy per critic).
    write_scenarios(done_dag, tight_stats="stats: {bootstrap_samples: 100}\nseeds: [0]\nrecord: {seeds: [0]}\n")
    listing = overlay(done_dag, "screening.yaml", "scenarios: [tight_stats]\n")
    assert "soft_return" not in planned(done_dag, listing, target="scenarios"), "a diagnosis, asked for by its file"
    target = "results/smoke/figures/soft_return.csv"
    result = snakemake(done_dag, "-j1", target, *SMOKE, listing)
    assert "rule train:" not in result.stdout + result.stderr, "it reads the runs the scenarios share"
    table = pd.read_csv(done_dag / target)
    smoke = config.load([done_dag / "config.yaml", done_dag / "tests/smoke.yaml"])
    expected = {f"tight_stats/{v}/seed0" for v in smoke["variants"]}
    assert set(table["policy"]) == expected and table["q_realised"].notna().any()
    assert (done_dag / "results/smoke/figures/soft_return.md").read_text().startswith("# Under SAC's objective")


@pytest.mark.slow
def test_a_screening_with_a_control_writes_what_the_critic_adds(done_dag):
    scenarios = done_dag / "paper" / "scenarios"
    scenarios.mkdir(exist_ok=True)
    (scenarios / "same.yaml").write_text("stats: {bootstrap_samples: 100}\n")
    (scenarios / "same_free.yaml").write_text(
        "sac: {critic_free_actor: true}\nvariants: [baseline]\nseeds: [0]\nrecord: {seeds: [0]}\n"
    )
    (done_dag / "screening.yaml").write_text("scenarios: [same, same_free]\n")
    target = "results/smoke/figures/critic_adds.csv"
    snakemake(done_dag, "-j2", target, *SMOKE, "screening.yaml")
    table = pd.read_csv(done_dag / target)
    pairs = table[["scenario", "control", "variant", "n_seeds"]].values.tolist()
    assert pairs == [["same", "same_free", "baseline", 1]]
    assert (done_dag / "results/smoke/figures/critic_adds.png").stat().st_size > 5_000
    # The main config is a twin too (the learned regime beside its control), named after its figures folder.
    (scenarios / "main_free.yaml").write_text((scenarios / "same_free.yaml").read_text())
    (done_dag / "screening.yaml").write_text("scenarios: [main_free]\n")
    result = snakemake(done_dag, "-j2", target, *SMOKE, "screening.yaml")
    assert "rule train:" not in result.stdout + result.stderr, "the control's runs are same_free's"
    table = pd.read_csv(done_dag / target)
    assert table[["scenario", "control", "variant"]].values.tolist() == [["figures", "main_free", "baseline"]]


@pytest.mark.slow
@pytest.mark.parametrize(
    ("scenario", "message"),
    [
        ("sac: {gamma: 0.9}", "sac.gamma: paper §4.1 says 0.98, config has 0.9"),
        ("runs: elsewhere", "sets runs; a scenario shares these with the main config"),
        ("sac: {episodes: many}", "sac.episodes: got 'many', expected a value of type integer"),
    ],
)
def test_a_scenario_that_changes_a_paper_value_stops_the_dag_before_any_job(tmp_path, scenario, message):
    from conftest import copy_repo

    repo = copy_repo(tmp_path)
    write_scenarios(repo, bad=scenario + "\n")
    listing = overlay(repo, "with_bad.yaml", "scenarios: [bad]\n")
    result = snakemake(repo, "-j2", *SMOKE, listing, check=False)
    assert result.returncode != 0 and message in result.stdout + result.stderr
    assert not (repo / "results").exists()


def test_every_command_declares_the_sections_it_reads():
    cfg = config.load(["config.yaml"])
    for command, sections in config.SECTIONS.items():
        assert set(sections) <= set(cfg), command
        sliced = yaml.safe_load(config.config_slice(cfg, sections))
        assert sliced == {k: cfg[k] for k in sections}, f"{command}: the slice must round-trip exactly"
        assert config.config_hash(sliced, sections) == config.config_hash(cfg, sections)


@pytest.mark.slow
def test_the_peer_and_showcase_targets_stay_outside_all(smoke_dag):
    assert planned(smoke_dag) == {}, "all is done without a peer run or the committed recording"
    plan = planned(smoke_dag, target="peers")
    learners, seeds = 2, 2
    assert plan == {"peer": learners * seeds, "peer_table": 1, "peers": 1, "config_slice": 1}
    out = snakemake(smoke_dag, "-n", "showcase", *SMOKE).stdout
    assert job_counts(out) == {"showcase_recording": 1, "showcase": 1}
    assert "--episodes 2 --variant attention --out results/smoke/figures/showcase_attention.rrd" in out
