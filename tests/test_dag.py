"""The real snakemake DAG: the smoke config end to end, twice, byte for byte; bad configs stop it at start."""

import json
import subprocess
import sys

import pandas as pd
import pytest
import yaml
from conftest import ROOT, copy_repo, snakemake, tree_bytes

from replication import config

SMOKE_FIGURES = "results/smoke/figures"
DETERMINISTIC = [
    "fig3_reward.png",
    "fig3_reward.svg",
    "fig4_steps.png",
    "fig4_steps.svg",
    "success_rate.png",
    "success_rate.svg",
    "fig1_episode.png",
    "fig1_episode.svg",
    "attention_weights.png",
    "attention_weights.svg",
    "table1_results.md",
    "table1_results.csv",
    "claims.md",
    "claims.csv",
    "reference.csv",
    "diagnostics.png",
    "diagnostics.svg",
]


@pytest.mark.slow
def test_smoke_dag_writes_every_output_and_only_under_results_smoke(smoke_dag):
    smoke = smoke_dag / "results" / "smoke"
    committed = tree_bytes(ROOT / "figures")  # what the copy started with
    after = tree_bytes(smoke_dag / "figures")
    assert after == committed, "the smoke DAG must not touch the committed figures/"
    cfg = yaml.safe_load((smoke_dag / "tests" / "smoke.yaml").read_text())
    (run_folder,) = (smoke / "runs").iterdir()  # one run configuration: runs/<hash>/
    merged = config.load([smoke_dag / "config.yaml", smoke_dag / "tests" / "smoke.yaml"])
    assert run_folder.name == config.config_hash(merged)
    assert config.load([run_folder / "config.yaml"], command="train") == {k: merged[k] for k in config.RUN_SECTIONS}
    spec = json.loads((run_folder / "env_spec.json").read_text())
    assert spec["check_env"]["passed"] and any(r.startswith("sac.episodes:") for r in spec["resized"])
    for variant in ("attention", "baseline"):
        for seed in cfg["seeds"]:
            run = run_folder / variant / f"seed{seed}"
            for name in (
                "episodes.csv",
                "eval.csv",
                "provenance.json",
                "model.pt",
                "diagnostics.csv",
                "final_eval.csv",
            ):
                assert (run / name).stat().st_size > 0
            assert (run_folder / "benchmarks" / "train" / f"{variant}_seed{seed}.tsv").exists()
            assert (run_folder / "logs" / "train" / f"{variant}_seed{seed}.log").exists()
    episodes = pd.read_parquet(smoke / "episodes.parquet")
    assert len(episodes) == 2 * len(cfg["seeds"]) * cfg["sac"]["episodes"]
    assert not episodes.duplicated(["variant", "seed", "episode"]).any()
    table = pd.read_csv(smoke / "figures" / "table1_results.csv")
    assert list(table.columns) == ["variant", "metric", "mean", "ci_low", "ci_high", "n_seeds"]
    assert set(table["n_seeds"]) == {len(cfg["seeds"])}
    heldout = table[table["metric"] == "heldout_success_rate"].set_index("variant")["mean"]
    finals = pd.concat(pd.read_csv(f) for f in run_folder.glob("*/seed*/final_eval.csv"))
    per_seed = finals.assign(success=finals["outcome"] == "success").groupby(["variant", "seed"])["success"].mean()
    assert heldout.to_dict() == pytest.approx(per_seed.groupby("variant").mean().to_dict()), "held-out success rows"
    claims = pd.read_csv(smoke / "figures" / "claims.csv")
    assert len(claims) == len(yaml.safe_load((smoke_dag / "paper" / "claims.yaml").read_text())["claims"])
    for name in DETERMINISTIC:
        path = smoke / "figures" / name
        assert path.stat().st_size > 1000 or path.suffix in (".md", ".csv"), name
    for variant in ("attention", "baseline"):
        recording = smoke / "recordings" / f"{variant}_seed0.rrd"
        verify = subprocess.run(
            [sys.executable, "-m", "rerun_cli", "rrd", "verify", str(recording)], capture_output=True, text=True
        )
        assert verify.returncode == 0, verify.stderr  # `rerun rrd verify FILE`
    assert not list(smoke.rglob("*.tmp")), "no temporary files may be left behind"
    references = pd.read_csv(smoke / "figures" / "reference.csv")
    assert references["policy"].tolist() == ["random", "straight", "scripted", "imitation"]
    imitation = json.loads((smoke / "imitation" / "provenance.json").read_text())
    baselines = [json.loads(p.read_text()) for p in run_folder.glob("baseline/seed*/provenance.json")]
    assert len(baselines) == len(cfg["seeds"]), "the imitation budget: the mean of the baseline runs"
    assert imitation["env_steps"] == round(sum(b["env_steps"] for b in baselines) / len(baselines))
    assert imitation["update_rounds"] == round(sum(b["update_rounds"] for b in baselines) / len(baselines))


@pytest.mark.slow
def test_smoke_dag_from_scratch_again_gives_identical_bytes(smoke_dag, smoke_replay):
    first = {name: (smoke_dag / SMOKE_FIGURES / name).read_bytes() for name in DETERMINISTIC}
    first["episodes.parquet"] = (smoke_dag / "results/smoke/episodes.parquet").read_bytes()
    repo = smoke_replay  # built from nothing on its own, beside smoke_dag; this test is its only reader
    for name in DETERMINISTIC:
        assert (repo / SMOKE_FIGURES / name).read_bytes() == first[name], f"{name} differs between two runs"
    assert (repo / "results/smoke/episodes.parquet").read_bytes() == first["episodes.parquet"]


@pytest.mark.slow
def test_report_embeds_the_figures(smoke_dag, tmp_path):
    # Written outside the shared smoke DAG: a report under results/smoke would be a new file to its fingerprint.
    snakemake(smoke_dag, "--configfile", "tests/smoke.yaml", "--report", str(tmp_path / "report.html"))
    html = (tmp_path / "report.html").read_text(errors="replace")
    for name in ("fig3_reward.png", "fig4_steps.png", "table1_results.md", "claims.md"):
        assert name in html


@pytest.mark.slow
def test_bad_config_stops_the_dag_before_any_job_naming_every_problem(tmp_path):
    repo = copy_repo(tmp_path)
    bad = "variants: [attention, transformer]\nseeds: []\nsac: {episodes: 0, batch_size: many}\n"
    (repo / "bad.yaml").write_text(bad)
    result = snakemake(repo, "-j2", "--configfile", "tests/smoke.yaml", "bad.yaml", check=False)
    assert result.returncode != 0
    for message in (
        "variants.1: got 'transformer', expected one of",
        "seeds: got [], expected at least 1 item(s)",
        "sac.episodes: got 0, expected a value >= 1",
        "sac.batch_size: got 'many', expected a value of type integer",
    ):
        assert message in result.stdout + result.stderr
    assert not (repo / "results").exists(), "no job may run on a bad config"


@pytest.mark.slow
@pytest.mark.parametrize("extra", [[], ["paper/ten_seeds.yaml"]], ids=["paper", "ten_seeds"])
def test_paper_dag_plans_two_training_runs_per_seed_and_scenario(tmp_path, extra):
    repo = copy_repo(tmp_path)
    plan = snakemake(repo, "-n", "-j2", *(["--configfile", *extra] if extra else [])).stdout
    merged = {}
    for name in ["config.yaml", *extra]:
        merged.update(yaml.safe_load((repo / name).read_text()))
    counts = dict(line.split() for line in plan.splitlines() if line.startswith(("train ", "validate_env ")))
    configs = 1 + len(merged["scenarios"])  # the main config and each scenario (config.yaml: competent)
    assert int(counts["train"]) == 2 * len(merged["seeds"]) * configs
    assert int(counts["validate_env"]) == configs
    outputs = [
        o.strip()
        for line in plan.splitlines()
        if line.strip().startswith("output:")
        for o in line.split(":", 1)[1].split(",")
    ]
    folders = (merged["results"] + "/", merged["figures"] + "/", merged["runs"] + "/")
    assert outputs and all(o.startswith(folders) for o in outputs)


@pytest.mark.slow
def test_cluster_profile_dry_runs(tmp_path):
    pytest.importorskip("snakemake_executor_plugin_slurm")
    repo = copy_repo(tmp_path)
    result = snakemake(repo, "--workflow-profile", "profiles/slurm", "--dry-run")
    assert "train" in result.stdout
