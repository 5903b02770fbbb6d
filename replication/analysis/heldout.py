"""The held-out comparison: the trained policies' final success beside the reference controllers'.

Both are measured on the same held-out set (the seeds of eval.csv and 200 reference seeds): the runs'
``final_eval.csv`` (final deterministic policy) and ``reference.csv`` (random, straight, scripted). It tells a
reader whether the learners learned the task at all before their difference is read.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import pandas as pd

from replication.analysis import stats
from replication.analysis.formats import format_number, format_rate, format_rate_ci
from replication.analysis.table import CSV_COLUMNS as TABLE_COLUMNS
from replication.contracts import COLLISIONS

HELDOUT_METRIC = "heldout_success_rate"
LEARNED_REFERENCES = {"imitation": "imitation of scripted"}  # references that are trained, not hand-written


def reference_label(policy: str) -> str:
    """How a reference.csv row is named in tables and legends: '<policy> controller', or what the learned one is."""
    return LEARNED_REFERENCES.get(policy, f"{policy} controller")


def per_seed(finals: pd.DataFrame) -> pd.DataFrame:
    """One row per (variant, seed): the run's held-out success, collision and timeout rates, return, steps."""
    rows = finals.assign(
        success=finals["outcome"] == "success",
        collision=finals["outcome"].isin(COLLISIONS),
        timeout=finals["outcome"] == "timeout",
    )
    grouped = rows.groupby(["variant", "seed"], sort=True)
    return grouped.agg(
        episodes=("outcome", "size"),
        success_rate=("success", "mean"),
        collision_rate=("collision", "mean"),
        timeout_rate=("timeout", "mean"),
        mean_return=("return", "mean"),
        mean_steps=("steps", "mean"),
        wall_share=("wall_share", "mean"),
    ).reset_index()


def success_by_variant(finals: pd.DataFrame, stats_cfg: Mapping, order: Sequence[str]) -> list[tuple]:
    """(variant, mean held-out success over seeds, CI low, CI high, n seeds), in ``order``."""
    seeds = per_seed(finals)
    out = []
    for variant in [v for v in order if v in set(seeds["variant"])]:
        x = seeds.loc[seeds["variant"] == variant, "success_rate"].to_numpy(dtype=float)
        mean, low, high = stats.mean_ci(x, stats_cfg["bootstrap_samples"], stats_cfg["seed"])
        out.append((variant, float(mean), float(low), float(high), len(x)))
    return out


def table_rows(finals: pd.DataFrame, stats_cfg: Mapping, order: Sequence[str]) -> pd.DataFrame:
    """Table 1's CSV rows of the held-out success: metric ``heldout_success_rate``, mean and CI over seeds."""
    rows = [
        {"variant": v, "metric": HELDOUT_METRIC, "mean": m, "ci_low": lo, "ci_high": hi, "n_seeds": n}
        for v, m, lo, hi, n in success_by_variant(finals, stats_cfg, order)
    ]
    return pd.DataFrame(rows, columns=TABLE_COLUMNS)


def sentence(finals: pd.DataFrame, references: pd.DataFrame, stats_cfg: Mapping, order: Sequence[str]) -> str:
    """One line: each variant's final held-out success (mean [95% CI] over seeds) beside the references'."""
    episodes = int(references["episodes"].iloc[0])
    trained = "; ".join(
        f"{v} {format_rate_ci(m, lo, hi)} ({n} seeds)"
        for v, m, lo, hi, n in success_by_variant(finals, stats_cfg, order)
    )
    refs = ", ".join(f"{r.policy} {format_rate(r.success_rate)}" for r in references.itertuples())
    return (
        f"Final deterministic policies on the held-out set ({episodes} env seeds): success {trained}. "
        f"Reference controllers on the same seeds: {refs}."
    )


def _cells(success: float, collision: float, timeout: float, mean_return: float, mean_steps: float) -> str:
    """A row's rates as percentages, its return and steps as quantities."""
    rates = [format_rate(float(x)) for x in (success, collision, timeout)]
    return " | ".join([*rates, format_number(float(mean_return)), format_number(float(mean_steps))])


def markdown_block(finals: pd.DataFrame, references: pd.DataFrame, stats_cfg: Mapping, order: Sequence[str]) -> str:
    """Table 1's reference block: the trained policies' held-out rates beside each reference controller's."""
    seeds = per_seed(finals)
    lines = [
        "## Held-out set: trained policies and reference controllers",
        "",
        sentence(finals, references, stats_cfg, order),
        "",
        "| policy | episodes | success | collision | timeout | return | steps |",
        "|---|---:|---:|---:|---:|---:|---:|",
    ]
    for variant in [v for v in order if v in set(seeds["variant"])]:
        part = seeds[seeds["variant"] == variant]
        means = part[["success_rate", "collision_rate", "timeout_rate", "mean_return", "mean_steps"]].mean()
        cells = _cells(*means)
        lines.append(f"| {variant} (mean of {len(part)} seeds) | {int(part['episodes'].iloc[0])} | {cells} |")
    for r in references.itertuples():
        cells = _cells(r.success_rate, r.collision_rate, r.timeout_rate, r.mean_return, r.mean_steps)
        lines.append(f"| {reference_label(r.policy)} | {r.episodes} | {cells} |")
    lines.append("")
    return "\n".join(lines)
