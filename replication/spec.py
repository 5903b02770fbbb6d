"""What the paper states (``paper/spec.yaml``), read and validated, and the world the test is judged in.

Each spec entry has a ``scope``. ``world``: the value is a condition of the test itself (a team of 8 UAVs is judged
with 8 UAVs). ``training``: the value shapes only how the learners train or are measured during training; wherever
a configuration departs from it, the held-out test, the references and the recordings put the paper's value back
(``judged``). The list of what the test puts back is this field, nowhere else.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from replication.config import read_yaml, schema, schema_problems
from replication.errors import SpecError

SPEC_PATH = Path("paper") / "spec.yaml"
SPEC_SCHEMA = "spec.schema.json"
WORLD, TRAINING = "world", "training"  # the two values of an entry's ``scope``


def default_spec() -> Path:
    """``paper/spec.yaml`` of the repository the command runs in (the current directory); SpecError if absent.

    The spec is the paper's data, not the package's: it is found from where the DAG runs, never from where the
    package is installed. Pass ``--spec`` to name another file.
    """
    path = Path.cwd() / SPEC_PATH
    if not path.is_file():
        raise SpecError(f"paper spec {SPEC_PATH} not found in {Path.cwd()}: run in the repository or pass --spec")
    return path


def load_spec(path: str | Path | None = None) -> dict[str, dict[str, Any]]:
    """Read the spec (default: ``default_spec()``): {config key: {"value", "section", "scope", ...}}; SpecError if bad.

    The shape of the file is ``spec.schema.json`` (beside ``config.schema.json``).
    """
    path = Path(path) if path is not None else default_spec()
    data = read_yaml(path, "paper spec", SpecError)
    problems = schema_problems(data, schema(SPEC_SCHEMA))
    if problems:
        raise SpecError(f"invalid paper spec {path}:\n  " + "\n  ".join(problems))
    return data


def without_scope(spec: Mapping[str, Mapping]) -> dict[str, dict]:
    """The spec with every entry's ``scope`` left out: what a run's validate-env trigger hashes (the field was added
    after the runs; its effect on a run is the judged env, which the DAG hashes where it differs)."""
    return {key: {k: v for k, v in entry.items() if k != "scope"} for key, entry in spec.items()}


def training_scoped(spec: Mapping[str, Mapping], section: str) -> dict[str, Any]:
    """{key below ``section``: the paper's value} of every training-scoped entry of one config section (e.g. env)."""
    prefix = section + "."
    return {
        key[len(prefix) :]: entry["value"]
        for key, entry in spec.items()
        if key.startswith(prefix) and entry["scope"] == TRAINING
    }


def same_value(paper: Any, actual: Any) -> bool:
    """Equal as the paper means it: numbers with ``math.isclose``, lists element by element, the rest with ==."""
    if isinstance(paper, bool) or isinstance(actual, bool):
        return type(paper) is type(actual) and paper == actual
    if isinstance(paper, int | float) and isinstance(actual, int | float):
        return math.isclose(paper, actual)
    if isinstance(paper, list | tuple) and isinstance(actual, list | tuple):
        return len(paper) == len(actual) and all(same_value(p, a) for p, a in zip(paper, actual, strict=True))
    return paper == actual


def _put_back(tree: Mapping[str, Any], paper: Mapping[str, Any]) -> dict[str, Any]:
    """``tree`` with each dotted key of ``paper`` that it holds and changes set back to the paper's value.

    Keys it lacks stay absent, and a value equal to the paper's is left as written (15.0 stays 15.0), so the judged
    env of a configuration that departs on no training-scoped key is its own env, to the byte.
    """
    out = dict(tree)
    for key, value in paper.items():
        head, _, rest = key.partition(".")
        if head not in out:
            continue
        if rest:
            out[head] = _put_back(out[head], {rest: value})
        elif not same_value(value, out[head]):
            out[head] = value
    return out


def judged(env_cfg: Mapping[str, Any], spec: Mapping[str, Mapping] | None = None) -> dict[str, Any]:
    """The env config the test is judged in: every training-scoped paper value put back, world-scoped ones kept.

    A departure may change how the learners train (crash-tolerant episodes, proximity shaping, a dearer crash),
    never how they are judged. ``spec`` defaults to ``load_spec()``. An optional key the config leaves out stays
    out (the env's default is the paper's value).
    """
    spec = load_spec() if spec is None else spec
    return _put_back(env_cfg, training_scoped(spec, "env"))


def world_scoped(keys: Iterable[str], spec: Mapping[str, Mapping]) -> list[str]:
    """The keys among ``keys`` whose scope is ``world``, sorted: the departures the test itself is judged under."""
    return sorted(k for k in keys if spec[k]["scope"] == WORLD)
