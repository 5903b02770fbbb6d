"""What the critic teaches: held-out success of a run minus that of its critic-free twin (issue 28).

A scenario's critic-free control (``sac.critic_free_actor: true``, everything else equal) trains the same actor
without the Q term of its loss. Per critic and per seed, the control's final held-out success is subtracted from
the scenario's (same seed: same layouts, same demonstrations); the mean of those paired differences over seeds,
with a bootstrap CI over seeds, is what the critic adds. The CSV is the figure's source data: the chart is drawn
from it alone.
"""

from __future__ import annotations

from collections.abc import Mapping

import matplotlib
import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from replication.analysis import curves, stats
from replication.analysis.formats import csv_text, format_points_ci, format_rate
from replication.errors import RunFileError
from replication.outputs import DPI, FIGURE_RC

COLUMNS = ["scenario", "control", "variant", "n_seeds", "with_q", "without_q", "critic_adds", "ci_low", "ci_high"]


def rows(seeds: pd.DataFrame, controls: Mapping[str, str], stats_cfg: Mapping) -> pd.DataFrame:
    """One row per (scenario, critic) that has a control: ``seeds`` holds (scenario, variant, seed, success_rate)
    of every run; ``controls`` maps each control scenario to the scenario it is the control of."""
    out = []
    for control, scenario in sorted(controls.items(), key=lambda item: item[1]):
        treated, free = (seeds[seeds["scenario"] == name] for name in (scenario, control))
        paired = treated.merge(free, on=["variant", "seed"], suffixes=("_q", "_free"))
        if paired.empty:
            raise RunFileError(f"critic adds: {scenario} and its control {control} share no (critic, seed) run")
        for variant, part in paired.groupby("variant", sort=True):
            with_q = part["success_rate_q"].to_numpy(dtype=float)
            without_q = part["success_rate_free"].to_numpy(dtype=float)
            mean, low, high = stats.mean_ci(with_q - without_q, stats_cfg["bootstrap_samples"], stats_cfg["seed"])
            out.append(
                {
                    "scenario": scenario,
                    "control": control,
                    "variant": variant,
                    "n_seeds": len(part),
                    "with_q": float(with_q.mean()),
                    "without_q": float(without_q.mean()),
                    "critic_adds": float(mean),
                    "ci_low": float(low),
                    "ci_high": float(high),
                }
            )
    return pd.DataFrame(out, columns=COLUMNS)


def to_csv(table: pd.DataFrame) -> str:
    return csv_text(table[COLUMNS])


def to_markdown(table: pd.DataFrame) -> str:
    """critic_adds.md: per scenario and critic, held-out success with the actor's Q term, without, and the
    difference with its CI over seeds."""
    lines = [
        "# What the critic adds: held-out success with the actor's Q term minus without",
        "",
        "Each control trains the same runs (same seeds, layouts and demonstrations) with `sac.critic_free_actor: "
        "true`: the critic still trains, but nothing of it reaches the actor. Final deterministic policies on the "
        "held-out set under the paper's episode rules; the difference is paired by seed, its 95% CI a bootstrap "
        "over seeds.",
        "",
        "| scenario | control | critic | seeds | held-out success with Q term | without | critic adds [95% CI] |",
        "|---|---|---|---:|---:|---:|---:|",
    ]
    for r in table.itertuples():
        lines.append(
            f"| {r.scenario} | {r.control} | {r.variant} | {r.n_seeds} | {format_rate(r.with_q)} | "
            f"{format_rate(r.without_q)} | {format_points_ci(r.critic_adds, r.ci_low, r.ci_high)} |"
        )
    return "\n".join(lines) + "\n"


def read(path) -> pd.DataFrame:
    """critic_adds.csv back, checked against its columns (the chart's source data)."""
    table = pd.read_csv(path)
    missing = [c for c in COLUMNS if c not in table]
    if missing:
        raise RunFileError(f"{path}: not a critic-adds table (missing column(s) {', '.join(missing)})")
    return table


def render(table: pd.DataFrame) -> Figure:
    """One row per scenario, one point per critic: what the critic adds with its CI; zero marked."""
    scenarios = list(dict.fromkeys(table["scenario"]))[::-1]  # first scenario on top
    variants = sorted(table["variant"].unique())
    offsets = dict(zip(variants, np.linspace(-0.15, 0.15, len(variants)) if len(variants) > 1 else [0.0], strict=True))
    with matplotlib.rc_context(FIGURE_RC):
        fig = Figure(figsize=(6.4, 1.3 + 0.35 * len(scenarios)), dpi=DPI)
        FigureCanvasAgg(fig)
        ax = fig.add_subplot()
        for variant in variants:
            part = table[table["variant"] == variant]
            y = part["scenario"].map(scenarios.index).to_numpy(dtype=float) + offsets[variant]
            x = part["critic_adds"].to_numpy(dtype=float)
            error = np.vstack([x - part["ci_low"].to_numpy(dtype=float), part["ci_high"].to_numpy(dtype=float) - x])
            color = curves.STYLES.get(variant, {"color": "#444444"})["color"]
            ax.errorbar(x, y, xerr=error, fmt="o", ms=4, capsize=2, color=color, label=variant, linewidth=1)
        ax.axvline(0.0, color="#7f7f7f", linewidth=0.8, linestyle="--")
        ax.set_yticks(range(len(scenarios)), scenarios, fontsize=8)
        ax.set_ylim(-0.6, len(scenarios) - 0.4)
        ax.set_xlim(-1.02, 1.02)
        ax.set_xlabel("held-out success with the actor's Q term minus without (95% CI over seeds)", fontsize=8)
        ax.grid(True, axis="x", linewidth=0.5, alpha=0.4)
        ax.legend(fontsize=7, frameon=False, loc="lower right")
        ax.set_title("What the critic adds", fontsize=10)
        fig.tight_layout()
    return fig
