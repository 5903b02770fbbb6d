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
from replication.analysis.by_run import episode_count, per_run, variants_in
from replication.outputs import DPI, FIGURE_RC

SIZE = (9.0, 4.8)  # inches: the right third holds the labels of the held-out levels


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


LABEL_GAP = 0.05  # least vertical distance between two right-edge labels, in axes fractions


def spread(positions: Sequence[float], gap: float = LABEL_GAP) -> list[float]:
    """Label positions (axes fractions, any order) moved apart by at least ``gap``, as little as possible, kept in
    [0, 1] where they fit: each keeps its rank, so a label sits beside its own line or the nearest free place."""
    order = np.argsort(positions, kind="stable")
    placed = np.asarray(positions, dtype=float)[order].copy()
    for k in range(1, len(placed)):
        placed[k] = max(placed[k], placed[k - 1] + gap)
    overflow = placed[-1] - 1.0 if len(placed) else 0.0
    if overflow > 0:  # push down from the top, keeping the gaps
        placed[-1] = 1.0
        for k in range(len(placed) - 2, -1, -1):
            placed[k] = min(placed[k], placed[k + 1] - gap)
    out = np.empty_like(placed)
    out[order] = placed
    return out.tolist()


def _include(ax, values: Sequence[float]) -> None:
    """Widen the y limits so that every value is in view."""
    low, high = ax.get_ylim()
    ax.set_ylim(min([low, *values]), max([high, *values]))


def draw_levels(ax, levels: Sequence[tuple[float, str, dict]]) -> None:
    """Horizontal held-out levels, each labelled in the right margin at its own height (not in the legend)."""
    low, high = ax.get_ylim()
    inside = [(v, label, style) for v, label, style in levels if low <= v <= high]
    heights = spread([(v - low) / (high - low) for v, _, _ in inside])
    for (value, label, style), y in zip(inside, heights, strict=True):
        line = {k: style[k] for k in ("color", "linestyle")}
        ax.axhline(value, linewidth=0.9, **line)
        ax.annotate(
            label,
            xy=(1.0, (value - low) / (high - low)),
            xytext=(1.02, y),
            xycoords="axes fraction",
            textcoords="axes fraction",
            va="center",
            ha="left",
            fontsize=7,
            color=line["color"],
            arrowprops={"arrowstyle": "-", "color": line["color"], "linewidth": 0.5, "shrinkA": 0, "shrinkB": 0},
        )


FIGURE_STEMS = {"fig3_reward": "reward", "fig4_steps": "steps", "success_rate": "success"}  # file stem -> kind
SOURCE_COLUMNS = ["element", "name", "x", "y", "low", "high", "n"]
SETTINGS = ("episodes", "bin_episodes", "bootstrap_samples")  # the source's `setting` rows: the axes and titles


def source_data(
    episodes: pd.DataFrame,
    kind: str,
    stats_cfg: Mapping,
    order: Sequence[str] = (),
    references: pd.DataFrame | None = None,
    peers: pd.DataFrame | None = None,
) -> pd.DataFrame:
    """Everything the figure of ``kind`` plots, one tidy row per point: each variant's binned curve (``curve``:
    bin end, mean, CI, runs), each reference controller's and peer's held-out level, and the ``setting`` rows."""
    if kind not in KINDS:
        raise ValueError(f"unknown figure kind {kind!r}; expected one of {', '.join(KINDS)}")
    rows = [
        {"element": "setting", "name": name, "y": value}
        for name, value in zip(
            SETTINGS, (episode_count(episodes), stats_cfg["bin_episodes"], stats_cfg["bootstrap_samples"]), strict=True
        )
    ]
    for curve in curves(episodes, kind, stats_cfg, order):
        rows += [
            {"element": "curve", "name": curve.variant, "x": x, "y": m, "low": lo, "high": hi, "n": curve.n_runs}
            for x, m, lo, hi in zip(curve.ends, curve.mean, curve.low, curve.high, strict=True)
        ]
    if references is not None:
        column = REFERENCE_COLUMNS[kind]
        rows += [
            {"element": "reference", "name": r.policy, "y": float(getattr(r, column))} for r in references.itertuples()
        ]
    if peers is not None:
        rows += [
            {"element": "peer", "name": r.learner, "y": float(r.heldout_success), "n": r.n_seeds}
            for r in peers.itertuples()
        ]
    return pd.DataFrame(rows, columns=SOURCE_COLUMNS)


def _source_curves(source: pd.DataFrame) -> list[Curve]:
    points = source[source["element"] == "curve"]
    return [
        Curve(
            variant,
            part["x"].to_numpy(dtype=np.int64),
            part["y"].to_numpy(dtype=float),
            part["low"].to_numpy(dtype=float),
            part["high"].to_numpy(dtype=float),
            int(part["n"].iloc[0]),
        )
        for variant, part in points.groupby("name", sort=False)
    ]


def _source_levels(source: pd.DataFrame) -> list[tuple[float, str, dict]]:
    levels = []
    for row in source[source["element"] == "reference"].itertuples():
        style = REFERENCE_STYLES.get(row.name, {"color": "#7f7f7f", "linestyle": ":"})
        levels.append((float(row.y), f"{heldout.reference_label(row.name)}: {row.y:.2f}", style))
    for row in source[source["element"] == "peer"].itertuples():
        style = PEER_STYLES[row.name]
        levels.append((float(row.y), f"{style['label']}: {row.y:.2f} (n={int(row.n)})", style))
    return levels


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
    return draw(source_data(episodes, kind, stats_cfg, order, references, peers), kind)


UNDERLAY_COLOR = "0.6"  # an earlier revision's curves, drawn beneath the current ones (``diff``)


def _draw_underlay(ax, underlay: pd.DataFrame, label: str) -> None:
    """Every curve of ``underlay`` in grey (its band lighter), one legend entry for them all."""
    for k, curve in enumerate(_source_curves(underlay)):
        ax.fill_between(curve.ends, curve.low, curve.high, color=UNDERLAY_COLOR, alpha=0.15, linewidth=0)
        ax.plot(
            curve.ends,
            curve.mean,
            color=UNDERLAY_COLOR,
            linestyle=(STYLES.get(curve.variant) or {"linestyle": ":"})["linestyle"],
            linewidth=1.4,
            label=label if k == 0 else None,
        )


def draw(source: pd.DataFrame, kind: str, underlay: pd.DataFrame | None = None, underlay_label: str = "") -> Figure:
    """The figure of ``kind`` from its source data alone (``source_data``, or its CSV read back); with
    ``underlay`` (another revision's source data of the same figure), its curves in grey beneath."""
    spec = KINDS[kind]
    settings = source[source["element"] == "setting"].set_index("name")["y"]
    n_episodes, bin_episodes, samples = (int(settings[name]) for name in SETTINGS)
    found = _source_curves(source)
    with matplotlib.rc_context(FIGURE_RC):
        fig = Figure(figsize=SIZE, dpi=DPI)
        FigureCanvasAgg(fig)
        ax = fig.add_subplot()
        if underlay is not None:
            _draw_underlay(ax, underlay, underlay_label)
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
        ax.set_xlabel(f"Training episode (end of each {bin_episodes}-episode bin)")
        ax.set_ylabel(spec.ylabel)
        ax.set_xlim(0, n_episodes)
        if kind == "success":
            ax.set_ylim(-0.02, 1.02)
        levels = _source_levels(source)
        if kind != "success":  # the curves and every level in view
            _include(ax, [v for v, _, _ in levels])
        draw_levels(ax, levels)
        ax.grid(True, linewidth=0.5, alpha=0.4)
        # The learners' legend under the axes, the held-out levels labelled in the right margin: neither covers data.
        ax.legend(loc="upper left", bbox_to_anchor=(0.0, -0.13), ncol=2, frameon=False, fontsize=8)
        fig.suptitle(spec.title, fontsize=12)
        ax.set_title(
            f"{n_episodes} episodes, {_seeds_phrase(found)}, mean \u00b1 95% bootstrap CI ({samples} resamples)",
            fontsize=9,
        )
        fig.subplots_adjust(left=0.08, right=0.68, top=0.86, bottom=0.2)
        if levels:
            ax.text(1.02, 1.04, "held-out levels", transform=ax.transAxes, fontsize=7, color="0.3", va="bottom")
    return fig
