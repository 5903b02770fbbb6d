"""paper/: a scenario names its base (`extends:`) instead of pasting it, so it means the same however it is run;
and every (study, scenario) keeps the run hash it had when its values were pasted (tests/run_hashes.json), so
moving values into a base retrained nothing. A new scenario or study adds its line there:
`python tests/test_paper_bases.py` rewrites the file."""

import json
from pathlib import Path

import pytest

from replication import config

ROOT = Path(__file__).resolve().parent.parent
HASHES = ROOT / "tests" / "run_hashes.json"
STUDIES = {  # a study's config files over config.yaml, as its README command passes them
    "main": [],
    "screening": ["paper/screening.yaml"],
    "departures": ["paper/departures.yaml"],
    "long_budget": ["paper/long_budget.yaml"],
    "learned": ["paper/scenarios/learned.yaml", "paper/learned.yaml"],
    "critic_takeover": ["paper/scenarios/competent.yaml", "paper/critic_takeover.yaml"],
    "critic_taught": ["paper/scenarios/ct_bc_hold150_until200_cql1.yaml", "paper/critic_taught.yaml"],
    "scaling": ["paper/scaling.yaml"],
    "critic_taught_scaling": ["paper/scenarios/ct_bc_hold150_until200_cql1.yaml", "paper/critic_taught_scaling.yaml"],
    "critic_taught_mirror": [
        "paper/scenarios/ct_bc_hold150_until200_cql1_mirror_terminal25.yaml",
        "paper/critic_taught_mirror.yaml",
    ],
    "critic_taught_mirror_scaling": [
        "paper/scenarios/ct_bc_hold150_until200_cql1_mirror_terminal25.yaml",
        "paper/critic_taught_mirror_scaling.yaml",
    ],
    "critic_taught_utd4": [
        "paper/scenarios/ct_mirror_terminal25_window1_without_gap_utd4.yaml",
        "paper/critic_taught_utd4.yaml",
    ],
    "critic_taught_utd4_scaling": [
        "paper/scenarios/ct_mirror_terminal25_window1_without_gap_utd4.yaml",
        "paper/critic_taught_utd4_scaling.yaml",
    ],
    "ten_seeds": ["paper/ten_seeds.yaml"],
    "seeds_5_9": ["paper/seeds_5_9.yaml"],
}


def run_hashes(root: Path = ROOT) -> dict[str, str]:
    """{study/scenario: run hash} of every scenario of every study, built the DAG's way (config.scenario_config)."""
    out = {}
    for study, files in STUDIES.items():
        main = config.load([root / "config.yaml", *(root / f for f in files)])
        out[f"{study}/main"] = config.config_hash(main)
        for name in main["scenarios"]:
            scenario = config.scenario_config(main, name, root / "paper" / "scenarios")
            out[f"{study}/{name}"] = config.config_hash(scenario)
    return out


def write() -> None:
    HASHES.write_text(json.dumps(run_hashes(), indent=1, sort_keys=True) + "\n")


def test_every_scenario_of_every_study_keeps_its_run_hash():
    committed = json.loads(HASHES.read_text())
    now = run_hashes()
    changed = {k: (committed.get(k), v) for k, v in now.items() if committed.get(k) != v}
    assert not changed, f"run hashes moved (their runs would retrain): {changed}"
    assert set(committed) == set(now), sorted(set(committed) ^ set(now))


def test_a_scenario_that_extends_competent_means_the_same_over_any_main_config():
    extending = [p for p in sorted((ROOT / "paper" / "scenarios").glob("*.yaml")) if "extends:" in p.read_text()]
    assert len(extending) >= 10
    literal = config.load([ROOT / "config.yaml"])
    competent = config.load([ROOT / "config.yaml", ROOT / "paper" / "bases" / "competent.yaml"])
    for path in extending:
        over_literal = config.scenario_config(literal, path.stem, path.parent)
        over_competent = config.scenario_config(competent, path.stem, path.parent)
        assert config.config_hash(over_literal) == config.config_hash(over_competent), path.name


def test_a_bad_extends_is_refused_naming_the_file(tmp_path):
    (tmp_path / "a.yaml").write_text("extends: b\nseeds: [0]\n")
    (tmp_path / "b.yaml").write_text("extends: a\n")
    with pytest.raises(config.ConfigError, match=r"b.yaml: extends: 'a' leads back to .*a.yaml \(a cycle\)"):
        config.read_overlay(tmp_path / "a.yaml")
    (tmp_path / "c.yaml").write_text("extends: missing\n")
    with pytest.raises(config.ConfigError, match=r"c.yaml: extends: got 'missing', expected the path .* not exist"):
        config.read_overlay(tmp_path / "c.yaml")
    (tmp_path / "e.yaml").write_text("extends: 3\n")
    with pytest.raises(config.ConfigError, match=r"e.yaml: extends: got 3, expected the path"):
        config.read_overlay(tmp_path / "e.yaml")


def test_the_scenario_index_is_the_one_the_files_and_summaries_give():
    from replication.analysis import scenario_index

    committed = (ROOT / scenario_index.INDEX).read_text()
    assert committed == scenario_index.to_markdown(ROOT), "stale: run python -m replication scenario-index"
    assert "| learned | `../bases/competent` |" in committed and "departures: baseline" in committed


def test_a_team_size_scenario_takes_its_result_from_the_study_that_ran_it():
    """Team-size summaries have rows by N, not by scenario: the N = 8 row of one study is not another's N = 8 file."""
    from replication.analysis import scenario_index

    rows = {line.split(" | ")[0][2:]: line for line in scenario_index.to_markdown(ROOT).splitlines()}
    assert "team size: attention" in rows["team8"] and "critic-taught" not in rows["team8"]
    assert rows["ct_taught_team8"].count("team size, critic-taught: ") == 2
    assert "team size: " not in rows["ct_taught_team8"]


if __name__ == "__main__":
    write()
