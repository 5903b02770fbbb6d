"""The screening summary: every scenario's final held-out performance side by side, and the scenarios ranked.

A scenario (``paper/scenarios/NAME.yaml``) changes only assumed values. Per (scenario, variant): the final
deterministic policies on the held-out set (mean over seeds of each run's rates, from ``final_eval.csv``),
the share of UAV-steps at a wall there, the training compute (update rounds x FLOPs per round), and how soon
training passes the ``straight`` controller: the end of the first bin whose training success, mean over seeds,
reaches straight's held-out success (empty when it never does).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import matplotlib
import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from replication.analysis import curves, heldout, stats
from replication.analysis.by_run import episode_count, per_run
from replication.analysis.formats import csv_text, format_count, format_number, format_rate
from replication.departures import judged_note
from replication.errors import RunFileError
from replication.outputs import DPI, FIGURE_RC

COLUMNS = [
    "scenario",
    "variant",
    "n_seeds",
    "episodes",
    "eval_success_rate",
    "eval_collision_rate",
    "eval_return",
    "eval_steps",
    "wall_share",
    "train_gflop",
    "passes_straight_episode",
]


def reference_success(references: pd.DataFrame, policy: str) -> float:
    """One reference controller's held-out success rate from reference.csv."""
    rows = references[references["policy"] == policy]
    if rows.empty:
        raise RunFileError(f"reference table: no row for policy {policy!r} (found {', '.join(references['policy'])})")
    return float(rows["success_rate"].iloc[0])


def binned_success(episodes: pd.DataFrame, variant: str, bin_episodes: int) -> tuple[np.ndarray, np.ndarray, int]:
    """A variant's training success per bin, mean over its seeds: (bin ends, means, number of seeds)."""
    _, values = per_run(episodes, variant, "success")
    ends, binned = stats.bin_episodes(values, bin_episodes)
    return ends, binned.mean(axis=0), len(values)


def first_bin_reaching(episodes: pd.DataFrame, variant: str, level: float, bin_episodes: int) -> int | None:
    """The last episode of the first bin whose training success, mean over seeds, is at least ``level``."""
    ends, means, _ = binned_success(episodes, variant, bin_episodes)
    reached = np.flatnonzero(means >= level)
    return int(ends[reached[0]]) if reached.size else None


def summary_rows(
    scenario: str, episodes: pd.DataFrame, finals: pd.DataFrame, gflop: pd.DataFrame, straight: float, bin_episodes: int
) -> list[dict]:
    """The summary rows of one scenario: one per variant, means over its seeds."""
    seeds = heldout.per_seed(finals).merge(gflop[["variant", "seed", "train_gflop"]], on=["variant", "seed"])
    rows = []
    for variant, part in seeds.groupby("variant", sort=True):
        rows.append(
            {
                "scenario": scenario,
                "variant": variant,
                "n_seeds": len(part),
                "episodes": episode_count(episodes[episodes["variant"] == variant]),
                "eval_success_rate": float(part["success_rate"].mean()),
                "eval_collision_rate": float(part["collision_rate"].mean()),
                "eval_return": float(part["mean_return"].mean()),
                "eval_steps": float(part["mean_steps"].mean()),
                "wall_share": float(part["wall_share"].mean()),
                "train_gflop": float(part["train_gflop"].mean()),
                "passes_straight_episode": first_bin_reaching(episodes, variant, straight, bin_episodes),
            }
        )
    return rows


DEPARTURES_COLUMN = "departures"  # only in a screening where some scenario departs: the keys it changes


def with_departures(summary: pd.DataFrame, departures: Mapping[str, list[str]]) -> pd.DataFrame:
    """The summary with a ``departures`` column (the paper values each scenario changes, space-separated), where
    any scenario departs; unchanged otherwise."""
    if not departures:
        return summary
    return summary.assign(**{DEPARTURES_COLUMN: [" ".join(sorted(departures.get(n, []))) for n in summary["scenario"]]})


def _columns(summary: pd.DataFrame) -> list[str]:
    return COLUMNS + ([DEPARTURES_COLUMN] if DEPARTURES_COLUMN in summary else [])


def to_csv(summary: pd.DataFrame) -> str:
    return csv_text(summary[_columns(summary)])


def to_markdown(summary: pd.DataFrame, references: pd.DataFrame) -> str:
    """summary.md: the table, best held-out success first, with the reference levels."""
    refs = ", ".join(f"{r.policy} {format_rate(r.success_rate)}" for r in references.itertuples())
    ordered = summary.sort_values(["eval_success_rate", "scenario", "variant"], ascending=[False, True, True])
    departs = DEPARTURES_COLUMN in summary
    lines = [
        "# Screening: final held-out performance per scenario",
        "",
        *(
            [
                "**Scenarios here depart from the paper** (last column; each scenario's departures.md). "
                + judged_note(k for keys in summary[DEPARTURES_COLUMN] for k in keys.split()),
                "",
            ]
            if departs
            else []
        ),
        f"Final deterministic policies on the held-out set ({int(references['episodes'].iloc[0])} env seeds), mean "
        f"over seeds of each run's rates. Reference controllers on the same seeds (success): {refs}.",
        "",
        "Training passes straight: the last episode of the first training bin whose success, mean over seeds,"
        " reaches the straight controller's (training episodes carry exploration noise).",
        "",
        "| scenario | variant | seeds | episodes | held-out success | collision | return | steps | wall share "
        "| GFLOP/run "
        "| training passes straight |" + (" departs from the paper in |" if departs else ""),
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|" + ("---|" if departs else ""),
    ]
    for r in ordered.itertuples():
        cells = (
            format_rate(r.eval_success_rate),
            format_rate(r.eval_collision_rate),
            format_number(r.eval_return),
            format_number(r.eval_steps),
            format_rate(r.wall_share),
            format_count(r.train_gflop),
        )
        keys = getattr(r, DEPARTURES_COLUMN, "") if departs else ""
        lines.append(
            f"| {r.scenario} | {r.variant} | {r.n_seeds} | {r.episodes} | "
            + " | ".join(cells)
            + f" | {_episode_or_never(r.passes_straight_episode)} |"
            + (f" {', '.join(f'`{k}`' for k in keys.split()) or 'nothing'} |" if departs else "")
        )
    return "\n".join(lines) + "\n"


def _episode_or_never(episode) -> str:
    return "never" if pd.isna(episode) else f"episode {int(episode)}"


def seed_success(scenario: str, finals: pd.DataFrame) -> pd.DataFrame:
    """Each run's final held-out success of one scenario: (scenario, variant, seed, success_rate)."""
    seeds = heldout.per_seed(finals)[["variant", "seed", "success_rate"]]
    return seeds.assign(scenario=scenario)[["scenario", "variant", "seed", "success_rate"]]


def ranked(means: pd.Series) -> list[str]:
    """The scenarios from the bottom row of the chart to the top: ascending by their best critic's mean held-out
    success (``means`` indexed by scenario and variant); ties keep alphabetical order."""
    best = means.groupby(level="scenario").max()
    return best.sort_values(ascending=True, kind="mergesort").index.tolist()


SOURCE_COLUMNS = ["element", "name", "variant", "seed", "success_rate"]


def source_data(seeds: pd.DataFrame, references: pd.DataFrame) -> pd.DataFrame:
    """What the ranked chart plots: each run's final held-out success (``run``: scenario, critic, seed) and each
    reference controller's (``reference``: its policy)."""
    runs = seeds.rename(columns={"scenario": "name"}).assign(element="run")
    levels = pd.DataFrame(
        {"element": "reference", "name": references["policy"], "success_rate": references["success_rate"]}
    )
    return pd.concat([runs, levels], ignore_index=True)[SOURCE_COLUMNS]


def draw(source: pd.DataFrame) -> Figure:
    """The ranked chart from its source data alone."""
    runs = source[source["element"] == "run"]
    seeds = runs.rename(columns={"name": "scenario"}).astype({"seed": "int64"})[
        ["scenario", "variant", "seed", "success_rate"]
    ]
    levels = source[source["element"] == "reference"]
    references = pd.DataFrame({"policy": levels["name"], "success_rate": levels["success_rate"]})
    return render(seeds.reset_index(drop=True), references.reset_index(drop=True))


def render(seeds: pd.DataFrame, references: pd.DataFrame) -> Figure:
    """The screening ranked: one row per scenario, best mean held-out success on top; each run's final held-out
    success as a point, the mean over seeds as a bar tick, one colour per critic; the reference controllers as
    vertical lines labelled at the top."""
    means = seeds.groupby(["scenario", "variant"], sort=True)["success_rate"].mean()
    order = ranked(means)
    variants = sorted(seeds["variant"].unique())
    offsets = dict(zip(variants, np.linspace(-0.18, 0.18, len(variants)) if len(variants) > 1 else [0.0], strict=True))
    top, bottom, row_height, axes_width, right = 1.15, 0.95, 0.3, 5.67, 0.23  # inches: labels, x label, legend
    height = top + bottom + row_height * len(order)
    axes_height = height - top - bottom
    with matplotlib.rc_context(FIGURE_RC):
        fig = Figure(figsize=(axes_width + right, height), dpi=DPI)  # widened once the names are measured
        FigureCanvasAgg(fig)
        ax = fig.add_subplot()
        ax.set_yticks(range(len(order)), order, fontsize=8)
        # The left margin fits the longest scenario name, measured as drawn, so no name is cut at the edge.
        renderer = fig.canvas.get_renderer()
        names = max(label.get_window_extent(renderer).width for label in ax.get_yticklabels()) / DPI
        left = math.ceil((names + 0.2) * 20) / 20
        width = left + axes_width + right
        fig.set_size_inches(width, height)
        fig.subplots_adjust(left=left / width, right=1 - right / width, top=1 - top / height, bottom=bottom / height)
        for variant in variants:
            color = curves.STYLES.get(variant, {"color": "#444444"})["color"]
            part = seeds[seeds["variant"] == variant]
            rows = part["scenario"].map(order.index).to_numpy(dtype=float) + offsets[variant]
            ax.scatter(part["success_rate"], rows, s=14, color=color, alpha=0.55, linewidths=0, zorder=3)
            mean = means.xs(variant, level="variant")
            y = np.array([order.index(name) for name in mean.index], dtype=float) + offsets[variant]
            label = f"{variant}: mean over seeds (points: each seed)"
            ax.scatter(mean.to_numpy(), y, marker="|", s=120, linewidths=2.0, color=color, zorder=4, label=label)
        ax.set_xlim(-0.02, 1.02)
        _draw_references(ax, references, axes_width)
        ax.set_ylim(-0.6, len(order) - 0.4)
        ax.set_xlabel("final held-out success rate (the paper's episode rules)", fontsize=9)
        ax.grid(True, axis="x", linewidth=0.5, alpha=0.4)
        ax.legend(
            loc="upper center",
            bbox_to_anchor=(0.5, -0.5 / axes_height),  # under the x label, in inches below the axes
            ncol=2,
            frameon=False,
            fontsize=7,
        )
        fig.suptitle("Screening ranked by final held-out success", fontsize=11, y=1 - 0.08 / height)
    return fig


def _draw_references(ax, references: pd.DataFrame, axes_width: float) -> None:
    """Each reference controller as a vertical line, labelled above the axes; labels closer than 3% of the axes
    width (``axes_width`` inches) are spread apart and joined to their line by a short leader."""
    refs = list(references.itertuples())
    axes_width_points = 72 * axes_width
    fractions = [(row.success_rate + 0.02) / 1.04 for row in refs]  # x in axes fractions (limits -0.02, 1.02)
    for row, at, x in zip(refs, fractions, curves.spread(fractions, gap=0.03), strict=True):
        style = curves.REFERENCE_STYLES.get(row.policy, {"color": "#7f7f7f", "linestyle": ":"})
        ax.axvline(row.success_rate, linewidth=0.9, zorder=1, **style)
        ax.annotate(
            f"{row.policy} {row.success_rate:.2f}",
            xy=(at, 1.0),
            xycoords="axes fraction",
            xytext=((x - at) * axes_width_points, 8),
            textcoords="offset points",
            rotation=90,
            ha="center",
            va="bottom",
            fontsize=7,
            color=style["color"],
            bbox={"boxstyle": "square,pad=0.1", "facecolor": "none", "edgecolor": "none"},  # the line stops at it
            arrowprops={"arrowstyle": "-", "color": style["color"], "linewidth": 0.5, "shrinkA": 0, "shrinkB": 0},
        )
