"""The paper values a configuration changes on purpose (its ``departures:``), as a table and as a header note.

The DAG and ``validate-env`` accept a difference from ``paper/spec.yaml`` only where ``departures`` lists it
(``checks.validate_env.with_departures``); every output folder of such a configuration says so: ``departures.md`` and
``departures.csv`` beside its figures, and a note under the title of its claims, table and summary.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import pandas as pd

from replication.spec import load_spec, world_scoped

COLUMNS = ["key", "section", "paper", "config", "reason"]
FILE_STEM = "departures"  # departures.md and departures.csv in a figures folder

# A training-scoped departure (paper/spec.yaml) changes how the learners train, never how they are judged.
JUDGED_UNDER_PAPER_RULES = (
    "Training only: the held-out test, the reference controllers and every claim's held-out measure run under the "
    "paper's episode rules (the first collision ends an episode; the paper's reward), so a success rate here means "
    "what it means in the literal regime. Training-episode measures (the curves, `*_last100`) follow the training "
    "rules."
)


def judged_note(keys: Iterable[str], spec: Mapping[str, Mapping] | None = None) -> str:
    """What the departures ``keys`` do to the test, from each key's scope in the spec (default: ``load_spec()``).

    Training-scoped only: the test runs under the paper's values. A world-scoped key (a team size) is the test's own
    condition: the held-out episodes, the references and the recordings fly at the configuration's value.
    """
    keys = sorted(set(keys))
    world = world_scoped(keys, load_spec() if spec is None else spec)
    if not world:
        return JUDGED_UNDER_PAPER_RULES
    text = (
        f"The test's own condition: {', '.join(f'`{k}`' for k in world)} (scope `world` in paper/spec.yaml) holds "
        "in the held-out test, the reference controllers and the recordings too, so a success rate here is measured "
        "at that value, under the paper's episode rules (the first collision ends an episode; the paper's reward)."
    )
    training = [k for k in keys if k not in world]
    if training:
        text += (
            f" The other departures ({', '.join(f'`{k}`' for k in training)}) are training only: the test puts the "
            "paper's values back. Training-episode measures (the curves, `*_last100`) follow the training rules."
        )
    return text


def table(rows: list[Mapping]) -> pd.DataFrame:
    """One row per listed departure (key, the paper's section and value, the config's value, the reason), by key."""
    return pd.DataFrame(sorted(rows, key=lambda r: r["key"]), columns=COLUMNS)


def to_csv(departures: pd.DataFrame) -> str:
    return departures.to_csv(index=False, lineterminator="\n")


def to_markdown(departures: pd.DataFrame, spec: Mapping[str, Mapping] | None = None) -> str:
    """departures.md: what this configuration changes from the paper, why, and what that does to the test."""
    lines = [
        f"# Departures from the paper: {len(departures)}",
        "",
        "The paper values this configuration changes on purpose; `validate-env` and the DAG refuse every other "
        'difference. See paper/ASSUMPTIONS.md, "Departures".',
        "",
        judged_note(departures["key"], spec),
        "",
        "| key | paper | here | why |",
        "|---|---|---|---|",
    ]
    lines += [f"| `{r.key}` | {r.paper} ({r.section}) | {r.config} | {r.reason} |" for r in departures.itertuples()]
    return "\n".join(lines) + "\n"


def note(keys, spec: Mapping[str, Mapping] | None = None) -> str:
    """The header line of a folder's claims.md, table1_results.md or summary.md whose configuration departs."""
    keys = sorted(keys)
    return (
        f"**Departs from the paper in {len(keys)} value(s)** ({', '.join(f'`{k}`' for k in keys)}; see "
        f"departures.md). {judged_note(keys, spec)}"
    )


def with_note(markdown: str, keys, spec: Mapping[str, Mapping] | None = None) -> str:
    """``markdown`` with ``note(keys, spec)`` under its title line; unchanged where nothing departs."""
    if not keys:
        return markdown
    title, _, rest = markdown.partition("\n")
    return f"{title}\n\n{note(keys, spec)}\n{rest}"


DEPARTS_LABEL = " (departs: "


def column_label(name: str, n_departures: int) -> str:
    """A regime's column header in the verdicts matrix: ``learned_5_seeds (departs: 3)`` where it departs."""
    return f"{name}{DEPARTS_LABEL}{n_departures})" if n_departures else name


def regime_name(label: str) -> str:
    """The regime's name (config.yaml ``regimes[].name``) in its ``column_label``."""
    return label.split(DEPARTS_LABEL)[0]
