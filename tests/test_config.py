"""Config loading, merging and validation: every kind of bad config fails with one line per problem."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml

from replication import config
from replication.config import ConfigError

ROOT = Path(__file__).resolve().parent.parent
BASE = yaml.safe_load((ROOT / "config.yaml").read_text())


def problems_of(cfg: dict) -> list[str]:
    """The problem lines of the ConfigError that ``validate`` raises for ``cfg``."""
    with pytest.raises(ConfigError) as excinfo:
        config.validate(cfg)
    header, *lines = str(excinfo.value).splitlines()
    assert header == "invalid configuration:"
    return [line.strip() for line in lines]


def with_change(path: str, value) -> dict:
    cfg = copy.deepcopy(BASE)
    *parents, leaf = path.split(".")
    node = cfg
    for part in parents:
        node = node[part]
    node[leaf] = value
    return cfg


def without(path: str) -> dict:
    cfg = copy.deepcopy(BASE)
    *parents, leaf = path.split(".")
    node = cfg
    for part in parents:
        node = node[part]
    del node[leaf]
    return cfg


def test_config_yaml_and_smoke_validate():
    cfg = config.load([ROOT / "config.yaml"])
    assert cfg["env"]["world_width"] == 800
    smoke = config.load([ROOT / "config.yaml", ROOT / "tests" / "smoke.yaml"])
    assert smoke["sac"]["episodes"] == 12 and smoke["env"]["world_width"] == 800


@pytest.mark.parametrize(
    ("path", "value", "expected"),
    [
        ("env.world_width", "wide", "env.world_width: got 'wide', expected a value of type number"),
        ("env.n_uavs", 2.5, "env.n_uavs: got 2.5, expected a value of type integer"),
        ("env.n_uavs", 3.0, "env.n_uavs: got 3.0, expected a value of type integer"),  # an int-valued float
        ("sac.buffer_size", 500000.0, "sac.buffer_size: got 500000.0, expected a value of type integer"),
        ("sac.episodes", True, "sac.episodes: got True, expected a value of type integer"),
        ("env.world_width", True, "env.world_width: got True, expected a value of type number"),
        ("sac.hidden_sizes", 256, "sac.hidden_sizes: got 256, expected a value of type array"),
        ("sac.gamma", 1.5, "sac.gamma: got 1.5, expected a value < 1"),
        ("exploration.pulse_prob", -0.1, "exploration.pulse_prob: got -0.1, expected a value >= 0"),
        ("env.max_turn_rate", 4.0, "env.max_turn_rate: got 4.0, expected a value <= 3.141592653589793"),
        ("env.uav_radius", 0, "env.uav_radius: got 0, expected a value > 0"),
        ("sac.episodes", 0, "sac.episodes: got 0, expected a value >= 1"),
        ("seeds", [], "seeds: got [], expected at least 1 item(s)"),
        ("seeds", [0, 0], "seeds: got [0, 0], expected unique items"),
        ("variants", ["attention", "transformer"], "variants.1: got 'transformer', expected one of"),
        ("results", "", "results: got '', expected a string of at least 1 character(s)"),
    ],
)
def test_bad_value_names_key_value_and_expectation(path, value, expected):
    (line,) = problems_of(with_change(path, value))
    assert line.startswith(expected), line


def test_unknown_variant_lists_the_allowed_ones():
    (line,) = problems_of(with_change("variants", ["transformer"]))
    assert line == "variants.0: got 'transformer', expected one of ['attention', 'baseline']"


def test_missing_key():
    assert problems_of(without("sac.tau")) == ["sac: missing required key(s) tau"]
    assert problems_of(without("env")) == ["<top level>: missing required key(s) env"]


def test_unknown_key():
    cfg = with_change("env.wind", 3)
    allowed = sorted(
        [*BASE["env"], "observation_frame", "obstacle_gap_scale", "on_collision"]
    )  # with the optional ones
    assert problems_of(cfg) == ["env: unknown key(s) wind; expected one of " + ", ".join(allowed)]
    (line,) = problems_of(with_change("sac.learning_rate", 1e-3))
    assert line.startswith("sac: unknown key(s) learning_rate; expected one of ")


def test_speed_min_not_below_speed_max():
    cfg = with_change("env.speed_min", 30)
    cfg["env"]["reward"]["v_opt"] = 30  # keep v_opt in range: the only problem is speed_min == speed_max
    assert problems_of(cfg) == ["env.speed_min: got 30, expected a value < env.speed_max (30)"]
    lines = problems_of(with_change("env.speed_min", 40))  # v_opt = 20 is then out of range too
    assert lines[0] == "env.speed_min: got 40, expected a value < env.speed_max (30)"
    assert lines[1].startswith("env.reward.v_opt: got 20")


def test_v_opt_outside_speed_range():
    (line,) = problems_of(with_change("env.reward.v_opt", 35))
    assert line == "env.reward.v_opt: got 35, expected a value in [env.speed_min, env.speed_max] = [5, 30]"


def test_record_seeds_must_be_training_seeds():
    (line,) = problems_of(with_change("record.seeds", [7]))
    assert line == "record.seeds: got [7], expected seeds listed in seeds [0, 1, 2, 3, 4]"


def test_one_line_per_problem():
    cfg = with_change("sac.gamma", 2.0)
    cfg["sac"]["episodes"] = 0
    cfg["env"]["n_uavs"] = "three"
    del cfg["train"]["eval_every"]
    lines = problems_of(cfg)
    assert len(lines) == 4
    assert sorted(line.split(":")[0] for line in lines) == ["env.n_uavs", "sac.episodes", "sac.gamma", "train"]


def test_merge_order_later_file_wins_key_by_key(tmp_path):
    first = tmp_path / "a.yaml"
    second = tmp_path / "b.yaml"
    first.write_text("env:\n  max_steps: 40\n  n_obstacles: 2\nsac:\n  episodes: 7\n")
    second.write_text("env:\n  max_steps: 60\n")
    cfg = config.load([ROOT / "config.yaml", first, second])
    assert cfg["env"]["max_steps"] == 60  # the last file wins
    assert cfg["env"]["n_obstacles"] == 2  # a key only the earlier override sets survives
    assert cfg["env"]["world_width"] == 800  # untouched keys keep the base value
    assert cfg["sac"]["episodes"] == 7
    assert cfg["env"]["reward"] == BASE["env"]["reward"]  # nested mappings merge, not replace
    cfg = config.load([ROOT / "config.yaml", second, first])
    assert cfg["env"]["max_steps"] == 40


def test_deep_merge_replaces_lists_and_leaves_inputs_alone():
    base = {"a": {"b": 1, "c": [1, 2]}, "d": 1}
    merged = config.deep_merge(base, {"a": {"c": [3]}, "e": 2})
    assert merged == {"a": {"b": 1, "c": [3]}, "d": 1, "e": 2}
    assert base == {"a": {"b": 1, "c": [1, 2]}, "d": 1}


def test_merged_bad_override_is_reported(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("sac:\n  batch_size: -3\n")
    with pytest.raises(ConfigError, match=r"sac.batch_size: got -3, expected a value >= 1"):
        config.load([ROOT / "config.yaml", bad])


def test_unreadable_and_malformed_files(tmp_path):
    with pytest.raises(ConfigError, match="cannot read config file"):
        config.load([tmp_path / "missing.yaml"])
    broken = tmp_path / "broken.yaml"
    broken.write_text("env: [unclosed\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        config.load([broken])
    listing = tmp_path / "list.yaml"
    listing.write_text("- 1\n- 2\n")
    with pytest.raises(ConfigError, match="top level must be a mapping, got list"):
        config.load([listing])
    with pytest.raises(ConfigError, match="no config file given"):
        config.load([])


def test_config_hash_ignores_output_folders():
    other = with_change("results", "elsewhere")
    assert config.config_hash(BASE) == config.config_hash(other)
    assert config.config_hash(BASE) != config.config_hash(with_change("sac.gamma", 0.97))
