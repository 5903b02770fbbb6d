"""Does a policy fly where `straight` cannot? Per run, its held-out layouts split by its outcome and straight's.

The `straight` reference flies each UAV at the target and succeeds on the layouts with no obstacle in the way. A
policy that has learned to fly around obstacles succeeds where straight fails; one that has fallen back to the
straight line succeeds and fails on the same layouts as straight (issue 28's plateau). Both are judged on the same
held-out layouts (same env seeds) under the paper's episode rules.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from replication.analysis.formats import csv_text, format_count, format_rate
from replication.errors import RunFileError

COLUMNS = [
    "scenario",
    "variant",
    "seed",
    "episodes",
    "success_rate",
    "straight_success_rate",
    "both",
    "policy_only",
    "straight_only",
    "neither",
    "agreement",
]


def rows(finals: pd.DataFrame, straight: pd.DataFrame) -> pd.DataFrame:
    """One row per run: ``finals`` holds (scenario, variant, seed, env_seed, outcome) of every run's held-out
    episodes, ``straight`` (scenario, env_seed, outcome) of straight's on each scenario's held-out env."""
    straight_ok = {
        (scenario, seed): outcome == "success"
        for scenario, seed, outcome in straight[["scenario", "env_seed", "outcome"]].itertuples(index=False)
    }
    out = []
    for (scenario, variant, seed), run in finals.groupby(["scenario", "variant", "seed"], sort=False):
        missing = [s for s in run["env_seed"] if (scenario, s) not in straight_ok]
        if missing:
            raise RunFileError(
                f"straight overlap: {scenario}'s held-out layouts {missing[:3]} were not flown by straight"
            )
        ok = run["outcome"].eq("success").to_numpy()
        reference = np.array([straight_ok[(scenario, s)] for s in run["env_seed"]])
        out.append(
            {
                "scenario": scenario,
                "variant": variant,
                "seed": int(seed),
                "episodes": len(run),
                "success_rate": float(ok.mean()),
                "straight_success_rate": float(reference.mean()),
                "both": int((ok & reference).sum()),
                "policy_only": int((ok & ~reference).sum()),
                "straight_only": int((~ok & reference).sum()),
                "neither": int((~ok & ~reference).sum()),
                "agreement": float((ok == reference).mean()),
            }
        )
    return pd.DataFrame(out, columns=COLUMNS)


def to_csv(table: pd.DataFrame) -> str:
    return csv_text(table[COLUMNS])


def to_markdown(table: pd.DataFrame) -> str:
    """straight_overlap.md: per scenario and critic (seeds pooled), where the policy succeeds against straight."""
    lines = [
        "# Where each policy flies against `straight`",
        "",
        "Final deterministic policies and the `straight` reference on the same held-out layouts, under the paper's "
        "episode rules; layouts counted over the seeds of each row. *Flies where straight fails* counts the layouts "
        "with an obstacle in straight's way that the policy gets around; *agreement* is the share of layouts on "
        "which the policy and straight both succeed or both fail (1 for a policy that is the straight line).",
        "",
        "| scenario | critic | seeds | layouts | held-out success | straight | both succeed | flies where straight "
        "fails | fails where straight flies | agreement |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    pooled = table.groupby(["scenario", "variant"], sort=False).agg(
        seeds=("seed", "size"),
        episodes=("episodes", "sum"),
        both=("both", "sum"),
        policy_only=("policy_only", "sum"),
        straight_only=("straight_only", "sum"),
        neither=("neither", "sum"),
    )
    for (scenario, variant), r in pooled.iterrows():
        success = (r.both + r.policy_only) / r.episodes
        straight = (r.both + r.straight_only) / r.episodes
        agreement = (r.both + r.neither) / r.episodes
        lines.append(
            f"| {scenario} | {variant} | {r.seeds} | {format_count(r.episodes)} | {format_rate(success)} | "
            f"{format_rate(straight)} | {format_count(r.both)} | {format_count(r.policy_only)} | "
            f"{format_count(r.straight_only)} | {format_rate(agreement)} |"
        )
    return "\n".join(lines) + "\n"
