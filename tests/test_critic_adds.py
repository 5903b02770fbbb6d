"""What the critic adds: a scenario's held-out success minus its critic-free control's, paired by seed; the DAG
writes it where a screening holds controls, and a control without its twin stops the DAG."""

import pandas as pd
import pytest
from conftest import copy_repo, snakemake

from replication.analysis import critic_adds
from replication.errors import RunFileError

STATS = {"bootstrap_samples": 200, "seed": 1}


def _seeds(rates: dict[tuple[str, str], list[float]]) -> pd.DataFrame:
    return pd.DataFrame(
        [
            {"scenario": scenario, "variant": variant, "seed": seed, "success_rate": rate}
            for (scenario, variant), values in rates.items()
            for seed, rate in enumerate(values)
        ]
    )


def test_the_critic_adds_the_paired_difference_per_critic_with_a_ci_over_seeds():
    seeds = _seeds(
        {
            ("learned", "baseline"): [0.9, 0.8, 0.7],
            ("learned_free", "baseline"): [0.5, 0.6, 0.7],
            ("learned", "attention"): [0.9, 0.9, 0.9],
            ("learned_free", "attention"): [0.9, 0.9, 0.9],
            ("other", "baseline"): [0.1, 0.1, 0.1],
        }
    )
    table = critic_adds.rows(seeds, {"learned_free": "learned"}, STATS).set_index("variant")
    assert list(table.index) == ["attention", "baseline"]
    baseline = table.loc["baseline"]
    assert baseline["critic_adds"] == pytest.approx(0.2) and baseline["n_seeds"] == 3
    assert (baseline["with_q"], baseline["without_q"]) == (pytest.approx(0.8), pytest.approx(0.6))
    assert baseline["ci_low"] <= 0.2 <= baseline["ci_high"] and baseline["ci_low"] >= 0.0  # diffs 0.4, 0.2, 0
    assert table.loc["attention", ["critic_adds", "ci_low", "ci_high"]].tolist() == [0.0, 0.0, 0.0]
    markdown = critic_adds.to_markdown(table.reset_index())
    assert "| learned | learned_free | baseline | 3 | 80.0% | 60.0% | +20.0 pp [0.0, +33.3] |" in markdown


def test_a_control_without_shared_seeds_is_named(tmp_path):
    seeds = _seeds({("a", "baseline"): [0.5], ("a_free", "attention"): [0.4]})
    with pytest.raises(RunFileError, match="a and its control a_free share no"):
        critic_adds.rows(seeds, {"a_free": "a"}, STATS)
    (tmp_path / "bad.csv").write_text("scenario,variant\nx,baseline\n")
    with pytest.raises(RunFileError, match="not a critic-adds table"):
        critic_adds.read(tmp_path / "bad.csv")


def test_the_chart_is_drawn_from_its_csv_alone_byte_for_byte(tmp_path):
    seeds = _seeds({("s", "baseline"): [0.9, 0.7], ("s_free", "baseline"): [0.3, 0.5]})
    path = tmp_path / "critic_adds.csv"
    path.write_text(critic_adds.to_csv(critic_adds.rows(seeds, {"s_free": "s"}, STATS)))
    from replication.outputs import save_figure

    for name in ("one", "two"):
        save_figure(critic_adds.render(critic_adds.read(path)), tmp_path / f"{name}.png", tmp_path / f"{name}.svg")
    assert (tmp_path / "one.png").read_bytes() == (tmp_path / "two.png").read_bytes()
    assert (tmp_path / "one.svg").read_bytes() == (tmp_path / "two.svg").read_bytes()


@pytest.mark.slow
def test_a_critic_free_control_without_its_twin_stops_the_dag_before_any_job(tmp_path):
    repo = copy_repo(tmp_path)
    lonely = "sac: {critic_free_actor: true, actor_gradient: own}\n"  # no scenario and not the main config trains it
    (repo / "paper" / "scenarios" / "lonely_free.yaml").write_text(lonely)
    (repo / "screening.yaml").write_text("scenarios: [lonely_free]\n")
    result = snakemake(repo, "-n", "--configfile", "tests/smoke.yaml", "screening.yaml", check=False)
    assert result.returncode != 0
    assert "scenario lonely_free: a critic-free control" in result.stdout + result.stderr
