"""``python -m replication validate-env``: the paper's values against config and env; deterministic summary."""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from replication import config
from replication import spec as spec_module
from replication.checks import validate_env as validate
from replication.contracts import OUTCOMES
from replication.world.env import MultiUAVEnv
from replication.world.params import EnvParams

ROOT = Path(__file__).resolve().parent.parent
SPEC = spec_module.load_spec(ROOT / "paper" / "spec.yaml")


def run_cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "replication", "validate-env", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )


@pytest.mark.slow
def test_validate_env_on_config_yaml_writes_deterministic_json(tmp_path):
    outs = [tmp_path / "a" / "env_spec.json", tmp_path / "b" / "env_spec.json"]
    for out in outs:
        result = run_cli("--config", "config.yaml", "--out", str(out))
        assert result.returncode == 0, result.stderr
        assert re.search(r"median env step: [0-9.]+ µs", result.stdout)
    assert outs[0].read_bytes() == outs[1].read_bytes()
    text = outs[0].read_text()
    for timing_word in ("\\u00b5s", "µs", "median", "seconds", "wall_", "wall clock", "date"):  # no timings or dates
        assert timing_word not in text
    summary = json.loads(text)
    assert set(summary) == {
        "assumptions",
        "check_env",
        "config_hash",
        "paper_values",
        "random_policy",
        "resized",
        "spaces",
    }
    assert summary["check_env"] == {"passed": True, "warnings": []}
    assert summary["spaces"]["observation"]["shape"] == [3, 31]
    assert summary["spaces"]["action"] == {"shape": [3, 2], "dtype": "float32", "low": -1.0, "high": 1.0}
    # validate-env checks the run sections (what shapes a run); the DAG checks the rest before any job starts. It
    # lists the entries that bear on the config: every required one; an optional one only where the config sets it.
    run_entries = validate.within(SPEC, dict.fromkeys(config.RUN_SECTIONS))
    assert set(summary["paper_values"]) == {k for k, e in run_entries.items() if not e.get("optional")}
    assert "variants" not in summary["paper_values"] and "env.world_width" in summary["paper_values"]
    assert summary["paper_values"]["env.world_width"] == {"section": "§3.1", "paper": 800, "config": 800, "env": 800}
    assert summary["resized"] == []
    assert "env.target_radius" in summary["assumptions"] and "env.world_width" not in summary["assumptions"]
    mix = summary["random_policy"]
    assert mix["episodes"] == 100 and sum(mix["outcomes"].values()) == 100
    assert set(mix["outcomes"]) == set(OUTCOMES) and mix["outcomes"]["collision_wall"] == 0  # walls are not lethal
    assert 1 <= mix["mean_length"] <= 300


def test_mismatch_fails_naming_key_values_and_section(tmp_path):
    text = (ROOT / "config.yaml").read_text()
    bad_text, count = re.subn(r"(?m)^(  world_width:) 800", r"\1 900", text)
    assert count == 1
    bad = tmp_path / "bad.yaml"
    bad.write_text(bad_text)
    out = tmp_path / "env_spec.json"
    result = run_cli("--config", str(bad), "--out", str(out))
    assert result.returncode != 0
    assert "env.world_width: paper §3.1 says 800, config has 900" in result.stderr + result.stdout
    assert not out.exists()
    assert list(tmp_path.iterdir()) == [bad]  # not even a temporary file


@pytest.mark.slow
def test_smoke_config_fails_unless_resizing_is_allowed(tmp_path):
    out = tmp_path / "env_spec.json"
    result = run_cli("--config", "config.yaml", "--config", "tests/smoke.yaml", "--out", str(out))
    assert result.returncode == 2 and "env.max_steps: paper §4.1 says 300, config has 40" in result.stderr
    assert not out.exists()
    result = run_cli("--config", "config.yaml", "--config", "tests/smoke.yaml", "--out", str(out), "--allow-resized")
    assert result.returncode == 0, result.stderr
    summary = json.loads(out.read_text())
    assert "env.max_steps: paper §4.1 says 300, config has 40" in summary["resized"]


def test_config_error_exits_2(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("sac:\n  gamma: 3\n")
    result = run_cli("--config", "config.yaml", "--config", str(bad), "--out", str(tmp_path / "x.json"))
    assert result.returncode == 2
    assert "sac.gamma: got 3, expected a value < 1" in result.stderr


# ---------------------------------------------------------------------- the spec itself
def test_spec_matches_the_paper_tags_of_config_yaml():
    """Every config line tagged "paper" is in the spec, and every spec key's config line is tagged "paper"."""
    tagged, stack = {}, []
    for line in (ROOT / "config.yaml").read_text().splitlines():
        match = re.match(r"^( *)([a-z_]+):(.*?)(#\s*(.*))?$", line)
        if not match or line.lstrip().startswith("#"):
            continue
        depth = len(match[1]) // 2
        stack[depth:] = [match[2]]
        if match[3].strip():  # a leaf
            tagged[".".join(stack)] = (match[5] or "").startswith("paper")
    paper_keys = {k for k, is_paper in tagged.items() if is_paper}
    spec_keys = {re.sub(r"\[\d+\]$", "", k) for k, entry in SPEC.items() if not entry.get("optional")}
    assert paper_keys == spec_keys
    assert all(k in tagged for k in spec_keys)
    # The departure knobs are optional: config.yaml leaves them out (their paper value), so its runs keep their hash.
    assert not {k for k, entry in SPEC.items() if entry.get("optional")} & set(tagged)


def test_spec_values_are_the_papers():
    values = {k: v["value"] for k, v in SPEC.items()}
    assert values["env.max_turn_rate"] == pytest.approx(math.pi / 6)
    assert values["exploration.action_bias[0]"] == 0.5
    assert values["sac.hidden_sizes"] == [256, 256]
    assert all(re.fullmatch(r"§\d(\.\d)?", v["section"]) for v in SPEC.values())


def test_compare_with_config_and_live_env():
    cfg = config.load([ROOT / "config.yaml"])
    assert validate.compare(SPEC, cfg, MultiUAVEnv(config=cfg["env"])) == []
    # an env that does not carry its config is reported against the env, even if the config is right
    (m,) = validate.compare(SPEC, cfg, MultiUAVEnv(params=EnvParams(n_obstacles=4)))
    assert str(m) == "env.n_obstacles: paper §3.1 says 5, env has 4"
    cfg["exploration"]["action_bias"] = [0.4, 0.0]
    del cfg["sac"]["alpha"]
    lines = [str(m) for m in validate.compare(SPEC, cfg)]
    assert lines == [
        "sac.alpha: paper §4.1 says 0.2, config has no such key",
        "exploration.action_bias[0]: paper §4.1 says 0.5, config has 0.4",
    ]


def test_same_value_and_lookup():
    assert spec_module.same_value(0.5235987755982988, math.pi / 6)
    assert spec_module.same_value(800, 800.0)
    assert not spec_module.same_value(0.98, 0.99)
    assert spec_module.same_value([256, 256], (256, 256))
    assert not spec_module.same_value([256, 256], [256])
    assert not spec_module.same_value(True, 1)
    tree = {"a": {"b": [1, 2]}}
    assert validate.lookup(tree, "a.b[1]") == 2
    for key in ("a.c", "a.b[2]", "a.b.c", "x"):
        with pytest.raises(KeyError):
            validate.lookup(tree, key)


def test_malformed_spec_is_a_config_error(tmp_path):
    spec = tmp_path / "spec.yaml"
    bad = {"env.world_width": {"value": 800}, "bad key!": {"value": 1, "section": "§1", "scope": "world"}}
    spec.write_text(yaml.safe_dump(bad))
    with pytest.raises(config.ConfigError) as excinfo:
        spec_module.load_spec(spec)
    assert len(str(excinfo.value).splitlines()) == 3
    with pytest.raises(config.ConfigError, match="cannot read paper spec"):
        spec_module.load_spec(tmp_path / "missing.yaml")
    spec.write_text(yaml.safe_dump({"env.n_uavs": {"value": 3, "section": "§3.1", "scope": "test"}}))
    expected = r"env.n_uavs.scope: got 'test', expected one of \['world', 'training'\]"
    with pytest.raises(config.ConfigError, match=expected):
        spec_module.load_spec(spec)


def test_only_the_spec_entries_a_config_sets_or_requires_bear_on_it():
    cfg = config.load(["config.yaml", "paper/scenarios/learned.yaml"])
    applying = validate.applying(SPEC, cfg)
    assert "sac.demonstration_bc" in applying and "train.demonstrations" in applying  # optional, and set
    assert "sac.demonstration_share" not in applying and "sac.n_step" not in applying  # optional, left out
    assert {k for k, e in SPEC.items() if not e.get("optional")} <= set(applying)


def test_one_judgement_sorts_each_difference_into_departed_resized_or_refused():
    root = Path(__file__).resolve().parent.parent
    spec = spec_module.load_spec(root / "paper" / "spec.yaml")
    cfg = config.load([root / "config.yaml"])
    cfg["sac"]["n_step"] = 3  # listed below: a departure
    cfg["sac"]["episodes"] = 30  # resizable: let through only with allow_resized
    cfg["sac"]["gamma"] = 0.9  # neither
    judged = validate.judge(spec, cfg, {"sac.n_step": "why", "sac.tau": "kept"}, allow_resized=True)
    assert [m.key for m in judged.departed] == ["sac.n_step"]
    assert [m.key for m in judged.resized] == ["sac.episodes"]
    assert [m.key for m in judged.refused] == ["sac.gamma"]
    assert judged.problems == [
        "departures.sac.tau: the config keeps the paper's value 0.01; list only the paper values it changes"
    ]
    strict = validate.judge(spec, cfg, {"sac.n_step": "why"})
    assert {m.key for m in strict.refused} == {"sac.episodes", "sac.gamma"} and not strict.problems
    env_slice = {"env": cfg["env"]}  # a job's slice: only its sections' entries are compared
    assert validate.judge(spec, env_slice, {}) == validate.Judgement([], [], [], [])
