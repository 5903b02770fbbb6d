"""Check the environment built from a config against what the paper states (``paper/spec.yaml``).

``compare(spec, cfg, env)`` lists every paper value that the merged config, or (for ``env.*`` keys) the live
env's ``EnvParams``/``RewardParams``, does not carry. ``report(cfg, spec)`` runs gymnasium's ``check_env`` on
the env of the config, rolls random-policy episodes and returns a deterministic summary: no timestamps, no
timings. The median step time is measured separately (``checks.timing.median_step_us``) and only printed,
never written.
"""

from __future__ import annotations

import dataclasses
import re
import warnings
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from gymnasium.utils.env_checker import check_env
from gymnasium.utils.passive_env_checker import env_render_passive_checker

from replication.config import config_hash
from replication.contracts import OUTCOMES
from replication.errors import CheckEnvError, SpecMismatch
from replication.spec import same_value
from replication.world.env import MultiUAVEnv
from replication.world.params import EnvParams

RANDOM_EPISODES = 100
ACTION_SEED = 0  # seed of the numpy Generator drawing the random policy's actions
_KEY = re.compile(r"^(?P<path>[A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z_][A-Za-z0-9_]*)*)(?:\[(?P<index>\d+)\])?$")


@dataclasses.dataclass(frozen=True)
class Mismatch:
    """A paper value that the config (or the env built from it) does not carry."""

    key: str
    section: str
    paper: Any
    where: str  # "config" or "env"
    actual: Any
    missing: bool = False
    resizable: bool = False  # a size or budget that reduced runs may shrink (spec ``resizable: true``)
    departed: bool = False  # listed under the config's ``departures``: a difference made on purpose, named

    def __str__(self) -> str:
        if self.missing:
            return f"{self.key}: paper {self.section} says {show(self.paper)}, {self.where} has no such key"
        return f"{self.key}: paper {self.section} says {show(self.paper)}, {self.where} has {show(self.actual)}"


def show(value: Any) -> str:
    """A spec or config value as the messages and departures.md print it: lists in brackets."""
    if isinstance(value, list | tuple):
        return "[" + ", ".join(show(v) for v in value) + "]"
    return str(value)


# ---------------------------------------------------------------------- the spec
def within(spec: Mapping[str, Mapping], cfg: Mapping) -> dict[str, Mapping]:
    """The spec entries whose top-level section ``cfg`` holds: a job's config slice is checked on its own keys."""
    return {k: v for k, v in spec.items() if _KEY.match(k)["path"].split(".")[0] in cfg}


def applying(spec: Mapping[str, Mapping], cfg: Mapping) -> dict[str, Mapping]:
    """The spec entries that bear on ``cfg``: every required one, and each optional one the config sets.

    An optional entry a config leaves out holds the paper's value by construction, so it is neither checked nor
    listed: a new optional entry changes no existing run's env_spec.json or rerun trigger.
    """
    return {k: v for k, v in spec.items() if not v.get("optional") or _sets(cfg, k)}


def _sets(cfg: Mapping, key: str) -> bool:
    try:
        lookup(cfg, key)
    except KeyError:
        return False
    return True


def lookup(tree: Mapping, key: str) -> Any:
    """The value at a spec key such as ``env.reward.divisor`` or ``exploration.action_bias[0]``; KeyError if absent."""
    match = _KEY.match(key)
    if match is None:
        raise KeyError(key)
    node: Any = tree
    for part in match["path"].split("."):
        if not isinstance(node, Mapping) or part not in node:
            raise KeyError(key)
        node = node[part]
    if match["index"] is not None:
        index = int(match["index"])
        if not isinstance(node, list | tuple) or index >= len(node):
            raise KeyError(key)
        node = node[index]
    return node


def _part_of(actual: Any, paper: Any) -> bool:
    """A non-empty list whose items all appear in the paper's list (a ``subset: true`` spec entry)."""
    return isinstance(actual, list | tuple) and bool(actual) and all(a in paper for a in actual)


def _env_value(params: EnvParams, key: str) -> Any:
    """The live env's value of an ``env.*`` spec key (a field of EnvParams or of its RewardParams)."""
    parts = key.split(".")[1:]
    node: Any = params
    for part in parts:
        if not dataclasses.is_dataclass(node) or part not in {f.name for f in dataclasses.fields(node)}:
            raise KeyError(key)
        node = getattr(node, part)
    return node


def compare(spec: Mapping[str, Mapping], cfg: Mapping, env: MultiUAVEnv | None = None) -> list[Mismatch]:
    """Every spec value against the config and, for ``env.*`` keys, against ``env.params``."""
    mismatches = []
    for key, entry in spec.items():
        paper, section, resizable = entry["value"], entry["section"], entry.get("resizable", False)
        try:
            actual = lookup(cfg, key)
        except KeyError:
            if not entry.get("optional"):
                mismatches.append(Mismatch(key, section, paper, "config", None, missing=True))
                continue
            actual = paper  # an optional key left out has the paper's value: the env's default says so below
        if env is not None and key.startswith("env."):
            try:
                live = _env_value(env.params, key)
            except KeyError:
                mismatches.append(Mismatch(key, section, paper, "env", None, missing=True))
                continue
            if not same_value(actual, live):  # the env does not carry its own config: never excusable
                mismatches.append(Mismatch(key, section, paper, "env", live))
                continue
        if entry.get("subset") and _part_of(actual, paper):
            continue
        if not same_value(paper, actual):
            mismatches.append(Mismatch(key, section, paper, "config", actual, resizable=resizable))
    return mismatches


def _leaves(tree: Mapping, prefix: str) -> dict[str, Any]:
    out = {}
    for name, value in tree.items():
        key = f"{prefix}.{name}"
        if isinstance(value, Mapping):
            out.update(_leaves(value, key))
        else:
            out[key] = value
    return out


def with_departures(
    spec: Mapping[str, Mapping], mismatches: Sequence[Mismatch], departures: Mapping[str, str] | Sequence[str]
) -> tuple[list[Mismatch], list[str]]:
    """The mismatches marked ``departed`` where the config's ``departures`` list them, and what is wrong with the list.

    A departure must name a key of the spec that the config does change (a paper value it keeps is no
    departure); a difference found in the config's own env (``where == "env"``) is never excusable.
    """
    changed = {m.key for m in mismatches if m.where == "config" and not m.missing}
    problems = []
    for key in departures:
        if key not in spec:
            problems.append(f"departures.{key}: not a key of paper/spec.yaml; a departure names a paper value")
        elif key not in changed:
            problems.append(
                f"departures.{key}: the config keeps the paper's value {show(spec[key]['value'])}; "
                "list only the paper values it changes"
            )
    marked = [
        dataclasses.replace(m, departed=True) if m.key in departures and m.key in changed else m for m in mismatches
    ]
    return marked, problems


@dataclasses.dataclass(frozen=True)
class Judgement:
    """A config judged against the paper: what it departs from, what it resizes, what it may not change."""

    departed: list[Mismatch]  # changed paper values listed under `departures`
    resized: list[Mismatch]  # smaller sizes and budgets let through by `allow_resized`
    refused: list[Mismatch]  # every other difference: the config may not run
    problems: list[str]  # departures that name no changed paper value


def judge(
    spec: Mapping[str, Mapping],
    cfg: Mapping,
    departures: Mapping[str, str] | Sequence[str],
    allow_resized: bool = False,
    env: MultiUAVEnv | None = None,
) -> Judgement:
    """The one judgement of a config (or a job's slice of one) against the spec, for the DAG, ``validate-env``
    and ``departures`` alike: the spec entries of its sections compared (``env`` adds the live env's values),
    the listed departures marked, and each difference sorted into departed, resized or refused."""
    marked, problems = with_departures(spec, compare(within(spec, cfg), cfg, env), departures)
    departed = [m for m in marked if m.departed]
    resized = [m for m in marked if m.resizable and not m.departed] if allow_resized else []
    refused = [m for m in marked if not m.departed and m not in resized]
    return Judgement(departed, resized, refused, problems)


def require_match(mismatches: Sequence[Mismatch]) -> None:
    """Raise SpecMismatch listing every mismatch, one per line, if there is any."""
    if mismatches:
        lines = "\n  ".join(str(m) for m in mismatches)
        raise SpecMismatch(f"{len(mismatches)} value(s) differ from the paper:\n  {lines}")


def assumptions(cfg: Mapping, spec: Mapping) -> dict[str, Any]:
    """The config's env values whose source is not the paper: env keys absent from the spec."""
    return {k: v for k, v in sorted(_leaves(cfg["env"], "env").items()) if k not in spec}


# ---------------------------------------------------------------------- the env
def run_check_env(env_cfg: Mapping) -> list[str]:
    """gymnasium's ``check_env`` on the env of ``env_cfg``, plus its render check on an ``rgb_array`` env.

    Returns check_env's warnings (sorted, deduplicated); raises CheckEnvError if a check fails.
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            check_env(MultiUAVEnv(config=env_cfg), skip_render_check=True)
            render_env = MultiUAVEnv(config=env_cfg, render_mode="rgb_array")
            render_env.reset(seed=0)
            env_render_passive_checker(render_env)
        except Exception as exc:  # the checkers signal failures with assorted exception types
            raise CheckEnvError(f"gymnasium check_env failed: {type(exc).__name__}: {exc}") from exc
    return sorted({str(w.message) for w in caught})


def random_rollouts(env: MultiUAVEnv, episodes: int = RANDOM_EPISODES, action_seed: int = ACTION_SEED) -> dict:
    """Uniform random actions (one seeded Generator) on env seeds 0..episodes-1: outcome mix and lengths."""
    rng = np.random.default_rng(action_seed)
    counts = dict.fromkeys(OUTCOMES, 0)
    lengths, returns = [], []
    shape = env.action_space.shape
    for env_seed in range(episodes):
        env.reset(seed=env_seed)
        total, steps = 0.0, 0
        while True:
            action = rng.uniform(-1.0, 1.0, size=shape).astype(np.float32)
            _, reward, terminated, truncated, info = env.step(action)
            total += reward
            steps += 1
            if terminated or truncated:
                break
        counts[info["outcome"]] += 1
        lengths.append(steps)
        returns.append(total)
    return {
        "episodes": episodes,
        "env_seeds": [0, episodes - 1],
        "action_seed": action_seed,
        "outcomes": counts,
        "outcome_share": {k: round(v / episodes, 6) for k, v in counts.items()},
        "mean_length": round(float(np.mean(lengths)), 6),
        "mean_return": round(float(np.mean(returns)), 6),
    }


def _space(space) -> dict:
    return {
        "shape": list(space.shape),
        "dtype": str(space.dtype),
        "low": float(np.min(space.low)),
        "high": float(np.max(space.high)),
    }


def _plain(value: Any) -> Any:
    return list(value) if isinstance(value, tuple) else value


def report(
    cfg: Mapping,
    spec: Mapping[str, Mapping],
    resized: Sequence[Mismatch] = (),
    episodes: int = RANDOM_EPISODES,
    departed: Sequence[Mismatch] = (),
) -> dict:
    """The deterministic summary of a config whose paper values all match but the ``resized`` and ``departed`` ones.

    Check ``compare`` first. Runs ``check_env`` (CheckEnvError if it fails) and the random-policy episodes;
    holds no timings.
    """
    env = MultiUAVEnv(config=cfg["env"])
    paper_values = {}
    for key, entry in sorted(spec.items()):
        try:
            configured = lookup(cfg, key)
        except KeyError:  # an optional key left out (compare has checked): the paper's value
            configured = entry["value"]
        row = {"section": entry["section"], "paper": entry["value"], "config": _plain(configured)}
        if key.startswith("env."):
            row["env"] = _plain(_env_value(env.params, key))
        paper_values[key] = row
    return {
        "config_hash": config_hash(cfg),
        "check_env": {"passed": True, "warnings": run_check_env(cfg["env"])},
        "spaces": {
            "observation": _space(env.observation_space),
            "action": _space(env.action_space),
            "n_agents": env.params.n_uavs,
            "obs_dim": env.params.obs_dim,
        },
        "paper_values": paper_values,
        "resized": [str(m) for m in resized],
        **({"departures": [str(m) for m in departed]} if departed else {}),
        "assumptions": assumptions(cfg, spec),
        "random_policy": random_rollouts(env, episodes),
    }
