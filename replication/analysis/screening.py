"""The screening summary: every scenario's final held-out performance side by side, and its success curves.

A scenario (``paper/scenarios/NAME.yaml``) changes only assumed values. Per (scenario, variant): the final
deterministic policies on the held-out set (mean over seeds of each run's rates, from ``final_eval.csv``),
the share of UAV-steps at a wall there, the training compute (update rounds x FLOPs per round), and how soon
training passes the ``straight`` controller: the end of the first bin whose training success, mean over seeds,
reaches straight's held-out success (empty when it never does).
"""

from __future__ import annotations

from collections.abc import Mapping

import matplotlib
import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from replication.analysis import curves, heldout, stats
from replication.analysis.aggregate import episode_count, per_run
from replication.analysis.formats import csv_text, format_number
from replication.departures import JUDGED_UNDER_PAPER_RULES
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
SCENARIO_STYLES = ("-", "--", "-.")  # cycled with matplotlib's 20 tab20 colours: 60 distinct lines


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
    refs = ", ".join(f"{r.policy} {format_number(r.success_rate)}" for r in references.itertuples())
    ordered = summary.sort_values(["eval_success_rate", "scenario", "variant"], ascending=[False, True, True])
    departs = DEPARTURES_COLUMN in summary
    lines = [
        "# Screening: final held-out performance per scenario",
        "",
        *(
            [
                "**Scenarios here depart from the paper** (last column; each scenario's departures.md). "
                + JUDGED_UNDER_PAPER_RULES,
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
        "| scenario | variant | seeds | episodes | success | collision | return | steps | wall share | GFLOP/run "
        "| training passes straight |" + (" departs from the paper in |" if departs else ""),
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|" + ("---|" if departs else ""),
    ]
    for r in ordered.itertuples():
        cells = (r.eval_success_rate, r.eval_collision_rate, r.eval_return, r.eval_steps, r.wall_share, r.train_gflop)
        keys = getattr(r, DEPARTURES_COLUMN, "") if departs else ""
        lines.append(
            f"| {r.scenario} | {r.variant} | {r.n_seeds} | {r.episodes} | "
            + " | ".join(format_number(float(c)) for c in cells)
            + f" | {_episode_or_never(r.passes_straight_episode)} |"
            + (f" {', '.join(f'`{k}`' for k in keys.split()) or 'nothing'} |" if departs else "")
        )
    return "\n".join(lines) + "\n"


def _episode_or_never(episode) -> str:
    return "never" if pd.isna(episode) else f"episode {int(episode)}"


def render(episodes: Mapping[str, pd.DataFrame], references: pd.DataFrame, stats_cfg: Mapping) -> Figure:
    """Training success curves (binned, mean over seeds) of every scenario, one panel per variant."""
    variants = sorted({v for frame in episodes.values() for v in frame["variant"].unique()})
    with matplotlib.rc_context(FIGURE_RC):
        fig = Figure(figsize=(6.0 * len(variants) + 2.6, 4.8), dpi=DPI)
        tab20 = matplotlib.colormaps["tab20"].colors
        colors = tab20[0::2] + tab20[1::2]  # the ten strong colours first, then their light twins
        FigureCanvasAgg(fig)
        for ax, variant in zip(fig.subplots(1, len(variants), squeeze=False)[0], variants, strict=True):
            for k, (scenario, frame) in enumerate(episodes.items()):
                if variant not in set(frame["variant"]):
                    continue
                ends, means, n_seeds = binned_success(frame, variant, stats_cfg["bin_episodes"])
                style = {"color": colors[k % 20], "linestyle": SCENARIO_STYLES[(k // 20) % 3]}
                ax.plot(ends, means, linewidth=1.4, **style, label=f"{scenario} (n={n_seeds})")
            curves.draw_references(ax, "success", references)
            ax.set_ylim(-0.02, 1.02)
            ax.set_title(f"{variant}: training success per {stats_cfg['bin_episodes']}-episode bin", fontsize=10)
            ax.set_xlabel("training episode (end of bin)")
            ax.grid(True, linewidth=0.5, alpha=0.4)
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False, fontsize=7)
        fig.suptitle("Screening: training success per scenario; reference controllers on the held-out set", fontsize=11)
        fig.tight_layout()
    return fig
