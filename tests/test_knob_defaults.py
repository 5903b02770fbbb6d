"""One home per optional knob: its default is the field default of the dataclass that reads it; the schema's
"left out means" text, the spec's paper value and config.yaml's comments are checked against that field."""

import dataclasses
import json
import re

import pytest
import yaml
from conftest import ROOT

from replication import spec
from replication.learn.sac import SACParams
from replication.learn.schedule import Schedule
from replication.world.params import EnvParams, RewardParams

# The dataclass each config section's keys are read into: the home of its optional keys' defaults.
HOMES = {"env": EnvParams, "env.reward": RewardParams, "sac": SACParams, "train": Schedule}
# "optional: left out means V ..." or "optional: left out or V means ...": V is the default.
LEFT_OUT = re.compile(r"optional: left out (?:or ([^\s,;()]+) means|means (?:the paper's )?([^\s,;()]+))")


def _optional_knobs(node: dict, path: tuple[str, ...] = ()) -> dict[str, str]:
    """{dotted key: schema description} of every optional key under the sections that have a home."""
    knobs = {}
    for name, child in node.get("properties", {}).items():
        key = (*path, name)
        if name not in node.get("required", []) and ".".join(path) in HOMES:
            knobs[".".join(key)] = child.get("description", "")
        if child.get("type") == "object":
            knobs.update(_optional_knobs(child, key))
    return knobs


KNOBS = _optional_knobs(json.loads((ROOT / "replication" / "config.schema.json").read_text()))


def _home_default(key: str):
    section, _, name = key.rpartition(".")
    fields = {f.name: f for f in dataclasses.fields(HOMES[section])}
    assert name in fields, f"{key}: optional in the schema, but {HOMES[section].__name__} has no field {name}"
    return fields[name].default


def test_every_optional_knob_has_a_home():
    assert len(KNOBS) >= 15
    for key in KNOBS:
        assert _home_default(key) is not dataclasses.MISSING, f"{key}: its home field has no default"


@pytest.mark.parametrize("key", sorted(KNOBS))
def test_the_schema_says_what_left_out_means_and_it_is_the_home_default(key):
    match = LEFT_OUT.search(KNOBS[key])
    assert match, f"{key}: its schema description does not say what leaving it out means"
    said = match.group(1) or match.group(2)
    assert yaml.safe_load(said) == _home_default(key), f"{key}: the schema says it means {said!r}"


def test_each_optional_spec_entry_is_its_knobs_home_default():
    optional = {k: e for k, e in spec.load_spec(ROOT / "paper" / "spec.yaml").items() if e.get("optional")}
    assert optional and set(optional) <= set(KNOBS)
    for key, entry in optional.items():
        assert entry["value"] == _home_default(key), f"paper/spec.yaml {key}: {entry['value']!r}"


def _config_comments() -> dict[str, str]:
    """{section: its comment lines} of config.yaml (an indented comment belongs to the section above it)."""
    comments, section = {}, None
    for line in (ROOT / "config.yaml").read_text().splitlines():
        if re.match(r"^[a-z_]+:", line):
            section = line.split(":")[0]
        elif section and line.lstrip().startswith("#") and line.startswith(" "):
            comments[section] = comments.get(section, "") + line + "\n"
    return comments


def test_config_yaml_names_every_optional_knob_with_its_home_default():
    comments = _config_comments()
    for key in KNOBS:
        section, _, rest = key.partition(".")
        text = comments.get(section, "")
        assert re.search(rf"\b{re.escape(rest)}\b", text), f"config.yaml's {section} comments do not name {rest}"
        for value in re.findall(rf"(?<![\w.]){re.escape(rest)}: ([^\s|,;()]+)", text):
            assert yaml.safe_load(value) == _home_default(key), f"config.yaml's comment gives {rest}: {value}"
