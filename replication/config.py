"""Configuration: load YAML files, merge them key by key, validate against the JSON schema.

Validation happens before any work is done; every problem is reported on its own line with the key
path, the offending value and what was expected.
"""

from __future__ import annotations

import copy
import hashlib
import json
import os
from collections.abc import Callable, Iterable, Mapping, Sequence
from importlib import resources
from pathlib import Path
from typing import Any

import jsonschema
import yaml

from replication.errors import ConfigError

__all__ = ["ConfigError", "config_hash", "load", "schema", "schema_path", "validate"]


# JSON Schema counts 3.0 as an integer; sizes and counts here must be Python ints (3.0 would crash numpy later).
_Validator = jsonschema.validators.extend(
    jsonschema.Draft202012Validator,
    type_checker=jsonschema.Draft202012Validator.TYPE_CHECKER.redefine(
        "integer", lambda _checker, value: isinstance(value, int) and not isinstance(value, bool)
    ),
)


CONFIG_SCHEMA = "config.schema.json"  # beside it: claims.schema.json (paper/claims.yaml), spec.schema.json


def schema(name: str = CONFIG_SCHEMA) -> dict:
    """A Draft 2020-12 JSON schema of the package: by default the merged configuration's (also the Snakefile's)."""
    return json.loads(resources.files("replication").joinpath(name).read_text())


def schema_path(name: str = CONFIG_SCHEMA) -> Path:
    """Filesystem path of a schema, for snakemake's ``validate()``."""
    return Path(str(resources.files("replication").joinpath(name)))


def deep_merge(base: Mapping, override: Mapping) -> dict:
    """Return ``base`` updated by ``override``: mappings merge recursively, everything else replaces."""
    merged = copy.deepcopy(dict(base))
    for key, value in override.items():
        if isinstance(value, Mapping) and isinstance(merged.get(key), Mapping):
            merged[key] = deep_merge(merged[key], value)
        else:
            merged[key] = copy.deepcopy(value)
    return merged


def read_yaml(path: str | Path, what: str, error: type[Exception] = ConfigError):
    """``yaml.safe_load`` of a file; an unreadable file or bad YAML raises ``error`` naming ``what`` and the path."""
    try:
        return yaml.safe_load(Path(path).read_text())
    except OSError as exc:
        raise error(f"cannot read {what} {path}: {exc.strerror}") from exc
    except yaml.YAMLError as exc:
        raise error(f"{what} {path} is not valid YAML: {exc}") from exc


EXTENDS = "extends"  # a config file's base: the path of another config file, relative to it, without ".yaml"


def _read_yaml(path: Path, what: str = "config file") -> dict:
    data = read_yaml(path, what)
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(f"{what} {path}: top level must be a mapping, got {type(data).__name__}")
    return data


def read_overlay(path: str | Path, what: str = "config file", _chain: tuple[Path, ...] = ()) -> dict:
    """A config file as a mapping with its ``extends:`` resolved: its base (itself read the same way) merged first,
    the file's own keys over it. A scenario that names its base means the same however it is run."""
    path = Path(path)
    data = _read_yaml(path, what)
    base = data.pop(EXTENDS, None)
    if base is None:
        return data
    base_path = Path(os.path.normpath(path.parent / f"{base}.yaml")) if isinstance(base, str) else None
    if base_path is None or not base_path.is_file():
        raise ConfigError(
            f"{path}: extends: got {base!r}, expected the path of a config file relative to it, without .yaml"
            + (f" ({base_path} does not exist)" if base_path else "")
        )
    if base_path.resolve() in _chain or base_path.resolve() == path.resolve():
        raise ConfigError(f"{path}: extends: {base!r} leads back to {base_path} (a cycle)")
    return deep_merge(read_overlay(base_path, "base file", (*_chain, path.resolve())), data)


SCENARIO_DIR = "paper/scenarios"
SHARED_WITH_MAIN = ("runs", "scenarios", "allow_resized", "regimes", "study")  # a scenario may not set these


def scenario_config(main: Mapping, name: str, scenario_dir: str | Path = SCENARIO_DIR) -> dict:
    """Scenario ``name`` (``<scenario_dir>/<name>.yaml``, its base resolved) over the main config, validated: its
    folders default to <results>/NAME and <figures>/NAME. What the DAG trains for a name in ``scenarios``."""
    path = Path(scenario_dir) / f"{name}.yaml"
    overlay = read_overlay(path, "scenario file")
    shared = sorted(set(SHARED_WITH_MAIN) & set(overlay))
    if shared:
        raise ConfigError(f"{path}: sets {', '.join(shared)}; a scenario shares these with the main config")
    folders = {"results": f"{main['results']}/{name}", "figures": f"{main['figures']}/{name}", "scenarios": []}
    try:
        return validate(deep_merge(deep_merge(main, folders), overlay))
    except ConfigError as exc:
        raise ConfigError(f"{path}: {exc}") from exc


def merged_as_written(paths: Iterable[str | Path]) -> dict:
    """The files merged as snakemake merges ``--configfile``s: as written, ``extends:`` keys and all."""
    merged: dict = {}
    for path in paths:
        merged = deep_merge(merged, _read_yaml(Path(path)))
    return merged


def _key_path(path: Sequence) -> str:
    return ".".join(str(p) for p in path) or "<top level>"


def _describe(error: jsonschema.ValidationError, key: str) -> str:
    """One line naming the key path, the value and what the schema expected."""
    if error.validator == "required":
        missing = [k for k in error.validator_value if k not in error.instance]
        return f"{key}: missing required key(s) {', '.join(missing)}"
    if error.validator == "additionalProperties":
        allowed = sorted(error.schema.get("properties", {}))
        extra = sorted(k for k in error.instance if k not in allowed)
        return f"{key}: unknown key(s) {', '.join(extra)}; expected one of {', '.join(allowed)}"
    expected = {
        "type": lambda v: f"a value of type {v}",
        "minimum": lambda v: f"a value >= {v}",
        "maximum": lambda v: f"a value <= {v}",
        "exclusiveMinimum": lambda v: f"a value > {v}",
        "exclusiveMaximum": lambda v: f"a value < {v}",
        "enum": lambda v: f"one of {v}",
        "minItems": lambda v: f"at least {v} item(s)",
        "uniqueItems": lambda v: "unique items",
        "minLength": lambda v: f"a string of at least {v} character(s)",
        "maxItems": lambda v: f"at most {v} item(s)",
        "minProperties": lambda v: f"at least {v} key(s)",
        "pattern": lambda v: f"a string matching {v}",
    }.get(error.validator, lambda v: f"{error.validator} {v}")(error.validator_value)
    return f"{key}: got {error.instance!r}, expected {expected}"


def _semantic_problems(cfg: Mapping) -> list[str]:
    """Cross-key rules a JSON schema cannot express."""
    problems = []
    env = cfg.get("env", {})
    if env.get("speed_min", 0) >= env.get("speed_max", float("inf")):
        problems.append(
            f"env.speed_min: got {env['speed_min']!r}, expected a value < env.speed_max ({env['speed_max']!r})"
        )
    v_opt = env.get("reward", {}).get("v_opt")
    if v_opt is not None and not env.get("speed_min", 0) <= v_opt <= env.get("speed_max", float("inf")):
        problems.append(
            f"env.reward.v_opt: got {v_opt!r}, expected a value in "
            f"[env.speed_min, env.speed_max] = [{env['speed_min']}, {env['speed_max']}]"
        )
    reward, sac = env.get("reward", {}), cfg.get("sac", {})
    if reward.get("proximity_coef", 0) and "gamma" in sac and reward.get("shaping_gamma", 0.98) != sac["gamma"]:
        problems.append(
            f"env.reward.shaping_gamma: got {reward.get('shaping_gamma', 0.98)!r}, expected sac.gamma "
            f"({sac['gamma']!r}) wherever env.reward.proximity_coef is set (else the shaping is not potential-based)"
        )
    bc, train = sac.get("demonstration_bc", 0), cfg.get("train")
    if bc and train is not None and not train.get("demonstrations", 0):  # a job's slice may hold sac without train
        problems.append(
            f"sac.demonstration_bc: got {bc!r}, expected 0 unless train.demonstrations > 0 (the behaviour-cloning term "
            f"needs demonstrations; train.demonstrations is {train.get('demonstrations', 0)!r})"
        )
    for key in ("demonstration_bc_until", "demonstration_bc_from", "demonstration_bc_q_filter"):
        if sac.get(key) and not bc:
            problems.append(
                f"sac.{key}: got {sac[key]!r}, expected it left out unless sac.demonstration_bc > 0 (it shapes the "
                f"behaviour-cloning term; sac.demonstration_bc is {bc!r})"
            )
    conservative = sac.get("demonstration_conservative", 0)
    if conservative and train is not None and not train.get("demonstrations", 0):
        problems.append(
            f"sac.demonstration_conservative: got {conservative!r}, expected 0 unless train.demonstrations > 0 (the "
            f"gap is taken on the demonstrated states; train.demonstrations is {train.get('demonstrations', 0)!r})"
        )
    share = sac.get("demonstration_share", 0)
    if share and train is not None and not train.get("demonstrations", 0):
        problems.append(
            f"sac.demonstration_share: got {share!r}, expected 0 unless train.demonstrations > 0 (the share is drawn "
            f"from the demonstrations; train.demonstrations is {train.get('demonstrations', 0)!r})"
        )
    start, until = sac.get("demonstration_bc_from", 0), sac.get("demonstration_bc_until", 0)
    if start and not 0 < start < until:
        problems.append(
            f"sac.demonstration_bc_from: got {start!r}, expected an episode before sac.demonstration_bc_until "
            f"({until!r}): the weight is held until the one and falls to 0 at the other"
        )
    episodes = sac.get("episodes")
    if until and episodes is not None and until > episodes:
        problems.append(
            f"sac.demonstration_bc_until: got {until!r}, expected an episode <= sac.episodes ({episodes!r}), or the "
            "cloning never stops"
        )
    return problems + _critic_problems(sac) + _event_critic_problems(env, sac) + _record_problems(cfg)


def _critic_problems(sac: Mapping) -> list[str]:
    """The critic's own widths must split across the attention heads; an ensemble is larger than the twin."""
    problems = []
    critic_hidden, heads = sac.get("critic_hidden_sizes"), sac.get("attention_heads")
    if critic_hidden and heads and critic_hidden[0] % heads:
        problems.append(
            f"sac.critic_hidden_sizes: got {critic_hidden!r}, expected a first width that is a multiple of "
            f"sac.attention_heads ({heads!r}): the attention critic's embedding is split across its heads"
        )
    ensemble = sac.get("critic_ensemble", 0)
    if ensemble in (1, 2):
        problems.append(f"sac.critic_ensemble: got {ensemble!r}, expected 0 (the paper's twin) or at least 3 critics")
    return problems


def _record_problems(cfg: Mapping) -> list[str]:
    """The recorded seeds must be trained seeds."""
    unknown = sorted(set(cfg.get("record", {}).get("seeds", [])) - set(cfg.get("seeds", [])))
    if unknown and "seeds" in cfg:
        return [f"record.seeds: got {unknown!r}, expected seeds listed in seeds {cfg['seeds']!r}"]
    return []


def _event_critic_problems(env: Mapping, sac: Mapping) -> list[str]:
    """What the event critics need: per-agent rewards, one-step targets, episodes a collision ends."""
    knobs = [k for k in ("collision_critic", "completion_critic") if sac.get(k, "none") != "none"]
    if not knobs:
        return []
    needs = {
        "sac.reward_assignment": (sac.get("reward_assignment"), "per_agent"),
        "sac.n_step": (sac.get("n_step", 1), 1),
        "env.on_collision": (env.get("on_collision", "terminate"), "terminate"),
    }
    needs |= {f"sac.{k}": (sac.get(k, 0), 0) for k in ("critic_ensemble", "critic_dropout")}  # twins, no dropout
    return [
        f"{key}: got {got!r}, expected {expected!r} wherever sac.{knobs[0]} is set (an event critic splits each "
        "agent's own event term off a one-step target in episodes a collision ends; it is a twin without dropout)"
        for key, (got, expected) in needs.items()
        if got is not None and got != expected
    ]


def schema_problems(data: Any, against: Mapping, key: Callable[[list], str] = _key_path) -> list[str]:
    """Every way ``data`` breaks the schema ``against``, one line each; ``key`` names a location from its path."""
    errors = sorted(_Validator(against).iter_errors(data), key=lambda e: (list(map(str, e.absolute_path)), e.validator))
    # jsonschema reports each missing required key as its own error; one line already names them all
    return list(dict.fromkeys(_describe(e, key(list(e.absolute_path))) for e in errors))


def validate(cfg: Mapping, sections: Iterable[str] | None = None) -> dict:
    """Validate a merged config; raise ConfigError listing every problem, one per line.

    With ``sections``, only those top-level keys are required (a job's config slice, see ``SECTIONS``).
    """
    rules = schema()
    if sections is not None:
        rules["required"] = sorted(set(sections))
    problems = schema_problems(cfg, rules)
    if not problems:
        problems = _semantic_problems(cfg)
    if problems:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(problems))
    return dict(cfg)


def load(paths: Iterable[str | Path], command: str | None = None) -> dict:
    """Read (each with its ``extends:`` base), merge (later files win, key by key) and validate config files.

    With ``command`` (a key of ``SECTIONS``), only that command's sections are required and only they are
    returned: reading any other section is a KeyError, so a job can never depend on a value its DAG rule's
    rerun trigger does not cover.
    """
    paths = list(paths)
    if not paths:
        raise ConfigError("no config file given: pass --config config.yaml")
    merged: dict = {}
    for path in paths:
        merged = deep_merge(merged, read_overlay(path))
    if command is None:
        return validate(merged)
    sections = SECTIONS[command]
    return {k: v for k, v in validate(merged, sections).items() if k in sections}


# What shapes a training run's bytes: the run's hash, its folder name and its env validation depend on these.
RUN_SECTIONS = ("env", "sac", "exploration", "train")

# The top-level config sections each command reads; the DAG gives each job a file with exactly these
# sections and reruns the job when (and only when) one of them changes.
SECTIONS: dict[str, tuple[str, ...]] = {
    "validate-env": RUN_SECTIONS,
    "train": RUN_SECTIONS,
    "final-eval": RUN_SECTIONS,
    "peer": RUN_SECTIONS,
    "imitation": RUN_SECTIONS,
    "reference": ("env", "exploration", "train"),
    "figure": ("stats", "variants"),
    "diagnostics-figure": ("stats", "variants"),
    "summary": ("stats",),
    "critic-adds": ("stats",),
    "team-size": ("stats",),
    "peer-table": ("stats",),
    "table": ("departures", "stats", "train", "variants"),
    "claims": ("departures", "env", "sac", "stats", "variants"),
    "departures": ("departures", *RUN_SECTIONS, "stats", "variants"),
    "record": ("env", "record"),
    "episode-figure": ("env",),
    "attention-figure": ("env",),
}


def config_hash(cfg: Mapping[str, Any], sections: Iterable[str] = RUN_SECTIONS) -> str:
    """Short SHA-256 of ``sections`` of a config (by default those that determine a training run's bytes)."""
    payload = json.dumps({k: cfg[k] for k in sections}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(payload.encode()).hexdigest()[:16]


def config_slice(cfg: Mapping[str, Any], sections: Iterable[str]) -> str:
    """The YAML text of ``sections`` of a config: a job's config file, the same bytes for the same values."""
    header = "# Written by the DAG: the config sections one job reads (see replication.config.SECTIONS).\n"
    return header + yaml.safe_dump({k: cfg[k] for k in sections}, sort_keys=True, default_flow_style=None)
