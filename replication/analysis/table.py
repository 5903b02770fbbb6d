"""Table 1: per variant, the end-of-training metrics as mean over seeds with a 95% bootstrap CI.

Every metric is first reduced to one number per run (seed) and then summarised over runs:

- ``*_last100``: the run's mean over its last training episodes. At paper scale (300 episodes) that is the
  last 100; a shorter run uses its last third, ``min(100, max(1, n // 3))`` episodes, and the markdown
  names the episodes used. ``collision_rate`` counts both kinds of collision.
- ``final_eval_*``: the run's last evaluation (deterministic policy on the fixed held-out env seeds).

The markdown adds the IQM over seeds per variant and, when both are present, attention - baseline: the
difference of means with its CI and the probability that a run of attention is better than a run of the
baseline (ties count half; "better" is lower for the collision rate, higher for the rest).
Numbers are printed with fixed format strings, so the same inputs give the same bytes.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from replication.analysis import stats
from replication.analysis.by_run import episode_count, variants_in, window_means, with_derived
from replication.analysis.formats import (
    csv_text,
    format_number,
    format_number_ci,
    format_points_ci,
    format_rate,
    format_rate_ci,
    format_share_ci,
    is_rate,
)
from replication.errors import RunFileError
from replication.variants import CONTROL, TREATMENT

CSV_COLUMNS = ["variant", "metric", "mean", "ci_low", "ci_high", "n_seeds"]
LAST_WINDOW = 100  # paper scale: the last 100 of 300 episodes


@dataclasses.dataclass(frozen=True)
class Metric:
    name: str
    table: str  # "episodes" or "eval"
    column: str
    description: str
    higher_is_better: bool = True


METRICS = (
    Metric("success_rate_last100", "episodes", "success", "training success rate"),
    Metric("return_last100", "episodes", "return", "training episode return"),
    Metric("steps_last100", "episodes", "steps", "training steps per episode"),
    Metric("collision_rate_last100", "episodes", "collision", "training collision rate", higher_is_better=False),
    Metric("coverage_last100", "episodes", "coverage", "training coverage (share of grid visited)"),
    Metric("final_eval_success_rate", "eval", "success_rate", "success rate at the final evaluation"),
    Metric("final_eval_return", "eval", "return", "return at the final evaluation"),
)


def last_window(n_episodes: int) -> tuple[int, int]:
    """The (first, last) training episodes of the ``*_last100`` metrics for a run of ``n_episodes``."""
    k = min(LAST_WINDOW, max(1, n_episodes // 3))
    return n_episodes - k + 1, n_episodes


def seed_values(
    episodes: pd.DataFrame, evals: pd.DataFrame, metric: Metric, variant: str
) -> tuple[list[int], np.ndarray]:
    """One value of ``metric`` per run of ``variant``: (seeds, values)."""
    n = episode_count(episodes)
    if metric.table == "episodes":
        first, last = last_window(n)
        return window_means(with_derived(episodes), variant, metric.column, first, last)
    part = evals[evals["variant"] == variant]
    if part.empty:
        raise RunFileError(f"the eval table has no runs of variant {variant!r}")
    final = part.loc[part.groupby("seed")["episode"].idxmax()].sort_values("seed")
    return [int(s) for s in final["seed"]], final[metric.column].to_numpy(dtype=float)


@dataclasses.dataclass(frozen=True)
class Results:
    per_variant: pd.DataFrame  # CSV_COLUMNS plus iqm
    differences: pd.DataFrame  # metric, difference, ci_low, ci_high, p_better, p_low, p_high
    n_episodes: int
    window: tuple[int, int]
    final_eval_episode: int


def compute(episodes: pd.DataFrame, evals: pd.DataFrame, stats_cfg: Mapping, order: Sequence[str] = ()) -> Results:
    samples, seed = stats_cfg["bootstrap_samples"], stats_cfg["seed"]
    variants = variants_in(episodes, order)
    rows, values = [], {}
    for variant in variants:
        for metric in METRICS:
            _, x = seed_values(episodes, evals, metric, variant)
            values[variant, metric.name] = x
            mean, low, high = stats.mean_ci(x, samples, seed)
            rows.append(
                {
                    "variant": variant,
                    "metric": metric.name,
                    "mean": float(mean),
                    "ci_low": float(low),
                    "ci_high": float(high),
                    "n_seeds": len(x),
                    "iqm": float(stats.iqm(x)),
                }
            )
    diffs = []
    if TREATMENT in variants and CONTROL in variants:
        for metric in METRICS:
            a, b = values[TREATMENT, metric.name], values[CONTROL, metric.name]
            d, d_low, d_high = stats.mean_difference_ci(a, b, samples, seed)
            better, worse = (a, b) if metric.higher_is_better else (b, a)
            p, p_low, p_high = stats.probability_of_improvement_ci(better, worse, samples, seed)
            diffs.append(
                {
                    "metric": metric.name,
                    "difference": float(d),
                    "ci_low": float(d_low),
                    "ci_high": float(d_high),
                    "p_better": float(p),
                    "p_low": float(p_low),
                    "p_high": float(p_high),
                }
            )
    n = episode_count(episodes)
    return Results(
        pd.DataFrame(rows, columns=[*CSV_COLUMNS, "iqm"]),
        pd.DataFrame(diffs, columns=["metric", "difference", "ci_low", "ci_high", "p_better", "p_low", "p_high"]),
        n,
        last_window(n),
        int(evals.groupby(["variant", "seed"])["episode"].max().min()),
    )


def to_csv(results: Results, heldout_rows: pd.DataFrame | None = None) -> str:
    """The per-variant rows, then (when given) the held-out success rows of ``heldout.table_rows``."""
    frames = [results.per_variant[CSV_COLUMNS]] + ([heldout_rows[CSV_COLUMNS]] if heldout_rows is not None else [])
    return csv_text(pd.concat(frames, ignore_index=True))


def to_markdown(results: Results, stats_cfg: Mapping, eval_episodes: int | None = None) -> str:
    first, last = results.window
    descriptions = {m.name: m.description for m in METRICS}
    rates = {m.name for m in METRICS if is_rate(m.column)}
    held_out = f" on {eval_episodes} held-out env seeds" if eval_episodes else ""
    lines = [
        "# Table 1: results per variant",
        "",
        f"Runs of {results.n_episodes} training episodes. `*_last100` metrics: each run's mean over training "
        f"episodes {first}\u2013{last} (the last {last - first + 1}; the last 100 at paper scale). "
        f"`final_eval_*`: each run's last evaluation (episode {results.final_eval_episode}, deterministic policy"
        f"{held_out}).",
        f"Mean over seeds with a 95% percentile-bootstrap CI ({stats_cfg['bootstrap_samples']} resamples, "
        f"seed {stats_cfg['seed']}); IQM = interquartile mean over seeds.",
        "",
    ]
    table = results.per_variant
    for variant in table["variant"].unique():
        part = table[table["variant"] == variant]
        lines += [
            f"## {variant} (n = {int(part['n_seeds'].iloc[0])} seeds)",
            "",
            "| metric | what | mean [95% CI] | IQM | seeds |",
            "|---|---|---:|---:|---:|",
        ]
        for row in part.itertuples(index=False):
            rate = row.metric in rates
            mean = (format_rate_ci if rate else format_number_ci)(row.mean, row.ci_low, row.ci_high)
            iqm = format_rate(row.iqm) if rate else format_number(row.iqm)
            lines.append(f"| {row.metric} | {descriptions[row.metric]} | {mean} | {iqm} | {row.n_seeds} |")
        lines.append("")
    if not results.differences.empty:
        lines += [
            "## attention \u2212 baseline",
            "",
            "Difference of the means over seeds (seeds of the two variants resampled independently) and the "
            "probability of improvement P(attention better): the share of (attention run, baseline run) pairs "
            "in which the attention run is better, ties counting half. Better is lower for "
            "collision_rate_last100 and higher for every other metric.",
            "",
            "| metric | attention \u2212 baseline [95% CI] | P(attention better) [95% CI] |",
            "|---|---:|---:|",
        ]
        for row in results.differences.itertuples(index=False):
            if row.metric in rates:
                difference = format_points_ci(row.difference, row.ci_low, row.ci_high)
            else:
                difference = format_number_ci(row.difference, row.ci_low, row.ci_high, signed=True)
            lines.append(f"| {row.metric} | {difference} | {format_share_ci(row.p_better, row.p_low, row.p_high)} |")
        lines.append("")
    return "\n".join(lines)
