"""The claims file (``paper/claims.yaml``): each claim's measure, table, metric, window and claimed direction, read
and checked against ``claims.schema.json`` and the rules that tie its fields together.

Windows are written in paper episodes (``paper_episodes``, 300) and scaled to the runs' length by
:func:`scale_window`, so the same file checks paper-scale and smoke runs.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from pathlib import Path

from replication.config import read_yaml, schema, schema_problems
from replication.errors import ClaimsError
from replication.variants import COMPARED, CONTROL, TREATMENT

VARIANTS = COMPARED  # (treatment, control): every comparison is treatment - control
COMPARISONS = {f"{TREATMENT} > {CONTROL}": 1, f"{CONTROL} > {TREATMENT}": -1}
TRENDS = {"increasing": 1, "decreasing": -1}
MEASURES = ("mean", "slope", "std_change", "episodes_to_threshold", "run_total")
TABLES = ("episodes", "eval", "provenance")
CLAIMS_SCHEMA = "claims.schema.json"  # beside config.schema.json


@dataclasses.dataclass(frozen=True)
class Claim:
    id: str
    text: str
    where: str
    measure: str
    table: str
    metric: str
    window: tuple[int, int]
    direction: str
    how: str
    variant: str | None = None
    reference_window: tuple[int, int] | None = None

    @property
    def within(self) -> bool:
        """A claim about one variant on its own (a trend), not a comparison of the two."""
        return self.direction in TRENDS

    @property
    def sign(self) -> int:
        return COMPARISONS.get(self.direction) or TRENDS[self.direction]


@dataclasses.dataclass(frozen=True)
class ClaimsFile:
    paper_episodes: int
    threshold_fraction: float
    claims: list[Claim]


def _window(value, where: str, paper_episodes: int) -> tuple[int, int]:
    ok = (
        isinstance(value, list)
        and len(value) == 2
        and all(isinstance(v, int) and not isinstance(v, bool) for v in value)
        and 1 <= value[0] <= value[1] <= paper_episodes
    )
    if not ok:
        raise ClaimsError(f"{where}: got {value!r}, expected [first, last] with 1 <= first <= last <= {paper_episodes}")
    return int(value[0]), int(value[1])


def _location(data, path: list) -> str:
    """A schema error's place in the claims file: ``claim 3 (reward_late) direction`` or a top-level key."""
    if len(path) >= 2 and path[0] == "claims":
        item = data["claims"][path[1]]
        named = f" ({item['id']})" if isinstance(item, dict) and "id" in item else ""
        return " ".join([f"claim {path[1] + 1}{named}", ".".join(map(str, path[2:]))]).strip()
    return ".".join(map(str, path)) or "<top level>"


def _rule_broken(item: Mapping) -> str | None:
    """The first rule tying a claim's fields together that ``item`` breaks (the schema checks each field)."""
    within = item["direction"] in TRENDS
    rules = (
        (
            (item["measure"] == "run_total") != (item["table"] == "provenance"),
            "measure run_total goes with table provenance, and only it",
        ),
        (
            within != (item["measure"] in ("slope", "std_change")),
            "measures slope and std_change (and only they) take increasing/decreasing",
        ),
        (
            within and item.get("variant") not in VARIANTS,
            f"variant: got {item.get('variant')!r}, expected one of {', '.join(VARIANTS)}",
        ),
        (not within and "variant" in item, "variant is only for increasing/decreasing claims"),
        (
            (item["measure"] == "std_change") != ("reference_window" in item),
            "reference_window is required by measure std_change, and only by it",
        ),
    )
    return next((message for broken, message in rules if broken), None)


def _claim(item: Mapping, label: str, paper_episodes: int) -> Claim:
    reference = item.get("reference_window")
    return Claim(
        id=item["id"],
        text=item["text"].strip(),
        where=item["where"],
        measure=item["measure"],
        table=item["table"],
        metric=item["metric"],
        window=_window(item["window"], f"{label}: window", paper_episodes),
        direction=item["direction"],
        how=" ".join(item["how"].split()),
        variant=item.get("variant"),
        reference_window=None
        if reference is None
        else _window(reference, f"{label}: reference_window", paper_episodes),
    )


def load_claims(path: str | Path) -> ClaimsFile:
    """Read ``paper/claims.yaml`` and check it against ``claims.schema.json`` and the rules between fields.

    Every problem names the claim (number and id) and the field.
    """
    path = Path(path)
    data = read_yaml(path, "claims file", ClaimsError)
    problems = schema_problems(data, schema(CLAIMS_SCHEMA), key=lambda where: _location(data, where))
    if problems:
        raise ClaimsError(f"invalid claims file {path}:\n  " + "\n  ".join(problems))
    claims, seen = [], set()
    for k, item in enumerate(data["claims"]):
        label = f"{path}: claim {k + 1} ({item['id']})"
        broken = "duplicate id" if item["id"] in seen else _rule_broken(item)
        if broken:
            raise ClaimsError(f"{label}: {broken}")
        seen.add(item["id"])
        claims.append(_claim(item, label, data["paper_episodes"]))
    return ClaimsFile(data["paper_episodes"], float(data.get("threshold_fraction", 0.5)), claims)


def scale_window(window: tuple[int, int], paper_episodes: int, n_episodes: int) -> tuple[int, int]:
    """Paper episodes [first, last] -> the run's episodes, rounding half up; never empty.

    first' = floor((first - 1) * n / P + 1/2) + 1 and last' = floor(last * n / P + 1/2), so consecutive paper
    windows stay consecutive and at n = P the window is unchanged.
    """
    first = math.floor((window[0] - 1) * n_episodes / paper_episodes + 0.5) + 1
    last = math.floor(window[1] * n_episodes / paper_episodes + 0.5)
    first = min(max(first, 1), n_episodes)
    return first, min(max(last, first), n_episodes)
