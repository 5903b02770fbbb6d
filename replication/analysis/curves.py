"""Learning-curve figures: Fig. 3 (episode return), Fig. 4 (steps per episode) and a success-rate curve.

Each curve is one variant: every run's training episodes averaged in bins of ``stats.bin_episodes``
episodes, then the mean over runs (seeds) with a 95% percentile-bootstrap band (seeded by ``stats.seed``).
The paper's scheme: blue solid line "with attention", red dashed line "without attention".

The figures are byte-deterministic: drawn on the Agg canvas (no pyplot, no global figure state) with a
fixed size, DPI and font (DejaVu Sans, shipped with matplotlib); SVG text as paths with a fixed hash salt
and no date; PNG without the Software tag.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence

import matplotlib
import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from replication.analysis import heldout, stats
from replication.analysis.aggregate import episode_count, per_run, variants_in
from replication.outputs import DPI, FIGURE_RC

SIZE = (7.0, 4.6)  # inches


@dataclasses.dataclass(frozen=True)
class Kind:
    column: str  # column of the episodes table
    ylabel: str
    title: str


KINDS: dict[str, Kind] = {
    "reward": Kind("return", "Episode return (team reward)", "Fig. 3: cumulative reward per training episode"),
    "steps": Kind("steps", "Steps per episode", "Fig. 4: steps per training episode"),
    "success": Kind("success", "Success rate (share of episodes)", "Mission success rate over training"),
}

STYLES: dict[str, dict] = {
    "attention": {"color": "#1f4fbf", "linestyle": "-", "label": "with attention"},
    "baseline": {"color": "#d62728", "linestyle": "--", "label": "without attention (baseline)"},
}
OTHER_COLORS = ("#2ca02c", "#9467bd", "#8c564b", "#7f7f7f")
# Reference controllers (reference.csv) as thin horizontal lines: the column drawn for each kind, and a style.
REFERENCE_COLUMNS = {"reward": "mean_return", "steps": "mean_steps", "success": "success_rate"}
REFERENCE_STYLES = {
    "scripted": {"color": "#2b2b2b", "linestyle": "-."},
    "straight": {"color": "#6b6b6b", "linestyle": ":"},
    "random": {"color": "#a0a0a0", "linestyle": (0, (1, 3))},
    "imitation": {"color": "#2ca02c", "linestyle": "-."},
}
# Peer learners (peer.csv) as horizontal lines of their final held-out success, in the success curve only.
PEER_STYLES = {
    "sb3_sac": {"color": "#ff7f0e", "linestyle": (0, (5, 2)), "label": "SB3 SAC, centralised, alpha 0.2"},
    "sb3_sac_auto": {"color": "#e377c2", "linestyle": (0, (5, 2)), "label": "SB3 SAC, centralised, auto alpha"},
}


@dataclasses.dataclass(frozen=True)
class Curve:
    """One variant's binned curve: bin end episodes, mean over runs and its CI, and the run count."""

    variant: str
    ends: np.ndarray
    mean: np.ndarray
    low: np.ndarray
    high: np.ndarray
    n_runs: int


def curves(episodes: pd.DataFrame, kind: str, stats_cfg: Mapping, order: Sequence[str] = ()) -> list[Curve]:
    """The binned mean curve with its 95% bootstrap band of every variant in ``episodes``."""
    column = KINDS[kind].column
    out = []
    for variant in variants_in(episodes, order):
        _, values = per_run(episodes, variant, column)
        ends, binned = stats.bin_episodes(values, stats_cfg["bin_episodes"])
        mean, low, high = stats.mean_ci(binned, stats_cfg["bootstrap_samples"], stats_cfg["seed"])
        out.append(Curve(variant, ends, mean, low, high, values.shape[0]))
    return out


def _seeds_phrase(found: list[Curve]) -> str:
    counts = {c.n_runs for c in found}
    if len(counts) == 1:
        n = counts.pop()
        return f"{n} seed{'s' if n != 1 else ''} per variant"
    return ", ".join(f"{c.variant}: {c.n_runs} seeds" for c in found)


def draw_references(ax, kind: str, references: pd.DataFrame) -> None:
    """Each reference controller's held-out level of ``kind`` as a thin labelled horizontal line."""
    column = REFERENCE_COLUMNS[kind]
    for row in references.itertuples():
        style = REFERENCE_STYLES.get(row.policy, {"color": "#7f7f7f", "linestyle": ":"})
        value = getattr(row, column)
        label = f"{heldout.reference_label(row.policy)} ({value:.2f}, held-out)"
        ax.axhline(value, linewidth=0.9, **style, label=label)


def draw_peers(ax, peers: pd.DataFrame) -> None:
    """Each peer learner's final held-out success (peer.csv) as a dashed horizontal line."""
    for row in peers.itertuples():
        style = PEER_STYLES[row.learner]
        label = f"{style['label']} ({row.heldout_success:.2f}, held-out, n={row.n_seeds})"
        ax.axhline(row.heldout_success, linewidth=1.1, color=style["color"], linestyle=style["linestyle"], label=label)


def render(
    episodes: pd.DataFrame,
    kind: str,
    stats_cfg: Mapping,
    order: Sequence[str] = (),
    references: pd.DataFrame | None = None,
    peers: pd.DataFrame | None = None,
) -> Figure:
    """The figure of ``kind`` (reward, steps or success) for every variant in ``episodes``, with the
    reference controllers' levels (``reference.csv``) and the peers' held-out success (``peer.csv``) when given."""
    if kind not in KINDS:
        raise ValueError(f"unknown figure kind {kind!r}; expected one of {', '.join(KINDS)}")
    spec = KINDS[kind]
    n_episodes = episode_count(episodes)
    found = curves(episodes, kind, stats_cfg, order)
    with matplotlib.rc_context(FIGURE_RC):
        fig = Figure(figsize=SIZE, dpi=DPI)
        FigureCanvasAgg(fig)
        ax = fig.add_subplot()
        for k, curve in enumerate(found):
            style = STYLES.get(curve.variant) or {
                "color": OTHER_COLORS[k % len(OTHER_COLORS)],
                "linestyle": ":",
                "label": curve.variant,
            }
            ax.fill_between(curve.ends, curve.low, curve.high, color=style["color"], alpha=0.18, linewidth=0)
            ax.plot(
                curve.ends,
                curve.mean,
                color=style["color"],
                linestyle=style["linestyle"],
                linewidth=1.8,
                marker="o",
                markersize=3,
                label=f"{style['label']} (n={curve.n_runs})",
            )
        if references is not None:
            draw_references(ax, kind, references)
        if peers is not None:
            draw_peers(ax, peers)
        ax.set_xlabel(f"Training episode (end of each {stats_cfg['bin_episodes']}-episode bin)")
        ax.set_ylabel(spec.ylabel)
        ax.set_xlim(0, n_episodes)
        if kind == "success":
            ax.set_ylim(-0.02, 1.02)
        ax.grid(True, linewidth=0.5, alpha=0.4)
        ax.legend(loc="best", frameon=False)
        fig.suptitle(spec.title, fontsize=12)
        ax.set_title(
            f"{n_episodes} episodes, {_seeds_phrase(found)}, mean \u00b1 95% bootstrap CI "
            f"({stats_cfg['bootstrap_samples']} resamples)",
            fontsize=9,
        )
        fig.tight_layout()
    return fig
