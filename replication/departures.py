"""The paper values a configuration changes on purpose (its ``departures:``), as a table and as a header note.

The DAG and ``validate-env`` accept a difference from ``paper/spec.yaml`` only where ``departures`` lists it
(``checks.validate_env.with_departures``); every output folder of such a configuration says so: ``departures.md`` and
``departures.csv`` beside its figures, and a note under the title of its claims, table and summary.
"""

from __future__ import annotations

from collections.abc import Mapping

import pandas as pd

COLUMNS = ["key", "section", "paper", "config", "reason"]
FILE_STEM = "departures"  # departures.md and departures.csv in a figures folder

# Departures change how the learners train, never how they are judged.
JUDGED_UNDER_PAPER_RULES = (
    "Training only: the held-out test, the reference controllers and every claim's held-out measure run under the "
    "paper's episode rules (the first collision ends an episode; the paper's reward), so a success rate here means "
    "what it means in the literal regime. Training-episode measures (the curves, `*_last100`) follow the training "
    "rules."
)


def table(rows: list[Mapping]) -> pd.DataFrame:
    """One row per listed departure (key, the paper's section and value, the config's value, the reason), by key."""
    return pd.DataFrame(sorted(rows, key=lambda r: r["key"]), columns=COLUMNS)


def to_csv(departures: pd.DataFrame) -> str:
    return departures.to_csv(index=False, lineterminator="\n")


def to_markdown(departures: pd.DataFrame) -> str:
    """departures.md: what this configuration changes from the paper, and why."""
    lines = [
        f"# Departures from the paper: {len(departures)}",
        "",
        "The paper values this configuration changes on purpose; `validate-env` and the DAG refuse every other "
        'difference. See paper/ASSUMPTIONS.md, "Departures".',
        "",
        JUDGED_UNDER_PAPER_RULES,
        "",
        "| key | paper | here | why |",
        "|---|---|---|---|",
    ]
    lines += [f"| `{r.key}` | {r.paper} ({r.section}) | {r.config} | {r.reason} |" for r in departures.itertuples()]
    return "\n".join(lines) + "\n"


def note(keys) -> str:
    """The header line of a folder's claims.md, table1_results.md or summary.md whose configuration departs."""
    keys = sorted(keys)
    return (
        f"**Departs from the paper in {len(keys)} value(s)** ({', '.join(f'`{k}`' for k in keys)}; see "
        f"departures.md). {JUDGED_UNDER_PAPER_RULES}"
    )


def with_note(markdown: str, keys) -> str:
    """``markdown`` with ``note(keys)`` under its title line; unchanged where nothing departs."""
    if not keys:
        return markdown
    title, _, rest = markdown.partition("\n")
    return f"{title}\n\n{note(keys)}\n{rest}"


def column_label(name: str, n_departures: int) -> str:
    """A regime's column header in the verdicts matrix: ``learned_5_seeds (departs: 3)`` where it departs."""
    return f"{name} (departs: {n_departures})" if n_departures else name
