"""The verdicts as a forest plot: every claim of paper/claims.yaml, one marker and 95% CI per regime.

Every row reads the same way: the axis is the probability that the claimed order holds (claims.csv's probability
of improvement read in the claimed direction: over seed pairs for a comparison, over seeds for a trend), so the
claimed direction is always to the right and 0.5 is "no effect". Rows are grouped by kind (reward, success,
steps, coverage, collisions, convergence, compute, trends), each group named at the left; the verdict words of
each regime sit in a column of their own at the right. Drawn from verdicts.csv; byte-deterministic like every
figure.
"""

from __future__ import annotations

import matplotlib
import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.transforms import blended_transform_factory

from replication.analysis import verdicts
from replication.outputs import DPI, FIGURE_RC

KINDS = ("reward", "success", "steps", "coverage", "collisions", "convergence", "compute", "trends")
BASE_WIDTH = 9.0  # inches, for up to three regimes
AXES_LEFT, AXES_WIDTH = 0.25, 0.47  # the axes' left edge and width, in widths of the base figure
VERDICT_COLUMN = 0.16  # width of one regime's column of verdict words right of the axes, in axes widths
LEGEND_ROW = 0.2  # inches: the height of one row of the legend (fontsize 8)
REGIME_STYLES = (  # one per regime, in the order of config.yaml's regimes
    {"color": "#1f4fbf", "marker": "o"},
    {"color": "#6a9bd8", "marker": "s"},
    {"color": "#d62728", "marker": "D"},
    {"color": "#2ca02c", "marker": "^"},
    {"color": "#9467bd", "marker": "v"},
    {"color": "#ff7f0e", "marker": "P"},
    {"color": "#8c564b", "marker": "X"},
    {"color": "#17becf", "marker": "*"},
    {"color": "#e377c2", "marker": "h"},
)
VERDICT_WORDS = {"supported": "supported", "not supported": "not supp.", "inconclusive": "inconcl."}


def kind(claim: str) -> str:
    """The group of a claim id: a trend (``*_trend_*``, ``*_settles_*``) or the measure its id begins with."""
    if "_trend_" in claim or "_settles_" in claim:
        return "trends"
    first = claim.split("_", 1)[0]
    return first if first in KINDS else "trends"


def rows(long: pd.DataFrame) -> pd.DataFrame:
    """The plotted rows of verdicts.csv: every claim (not the held-out row) with its kind, grouped in KINDS order."""
    data = long[long["prob_claimed"].notna()].copy()
    data["kind"] = data["claim"].map(kind)
    order = {c: k for k, c in enumerate(dict.fromkeys(data["claim"]))}
    data["rank"] = data["kind"].map(KINDS.index) * 1000 + data["claim"].map(order)
    return data.sort_values(["rank"], kind="mergesort").drop(columns="rank").reset_index(drop=True)


def render(long: pd.DataFrame) -> Figure:
    """The forest plot of verdicts.csv's long table."""
    data = rows(long)
    regimes = list(dict.fromkeys(long["regime"]))
    claims = list(dict.fromkeys(data["claim"]))
    y = {c: len(claims) - 1 - k for k, c in enumerate(claims)}
    offsets = np.linspace(0.22, -0.22, len(regimes)) if len(regimes) > 1 else np.zeros(1)
    with matplotlib.rc_context(FIGURE_RC):
        # The axes keep their size in inches; each regime past the third widens the figure by one verdict column.
        width = BASE_WIDTH + VERDICT_COLUMN * AXES_WIDTH * BASE_WIDTH * max(0, len(regimes) - 3)
        # The legend: one row of regimes up to four; past that three a row (it is centred on the axes, left of the
        # verdict columns, and four long labels a row would reach past the figure's left edge). Each row past the
        # second heightens the figure above the axes, which keep their size and place in inches.
        columns = len(regimes) if len(regimes) <= 4 else 3
        base_height = 0.36 * len(claims) + 1.9
        height = base_height + LEGEND_ROW * max(0, -(-len(regimes) // columns) - 2)
        fig = Figure(figsize=(width, height), dpi=DPI)
        FigureCanvasAgg(fig)
        scale = base_height / height
        ax = fig.add_axes((AXES_LEFT * BASE_WIDTH / width, 0.1 * scale, AXES_WIDTH * BASE_WIDTH / width, 0.8 * scale))
        for r, regime in enumerate(regimes):
            style = REGIME_STYLES[r % len(REGIME_STYLES)]
            part = data[data["regime"] == regime]
            ys = np.array([y[c] for c in part["claim"]]) + offsets[r]
            ax.hlines(ys, part["prob_low"], part["prob_high"], color=style["color"], linewidth=1.4)
            ax.plot(part["prob_claimed"], ys, linestyle="none", markersize=5, label=regime, **style)
            for yy, verdict, moved in zip(ys, part["verdict"], verdicts.moved(part), strict=True):
                ax.text(
                    1.04 + VERDICT_COLUMN * r,
                    yy,
                    VERDICT_WORDS.get(verdict, verdict) + (verdicts.MOVED_MARK if moved else ""),
                    color=style["color"],
                    fontsize=6.5,
                    va="center",
                    transform=ax.get_yaxis_transform(),
                )
        ax.axvline(0.5, color="#555555", linewidth=0.9, linestyle="--")
        ax.set_yticks([y[c] for c in claims], claims, fontsize=8)
        for k in range(1, len(claims)):
            if kind(claims[k]) != kind(claims[k - 1]):
                ax.axhline(y[claims[k]] + 0.5, color="#cccccc", linewidth=0.6)
        # Each group's kind at the figure's left edge, level with the middle of its rows.
        at_left = blended_transform_factory(fig.transFigure, ax.transData)
        for group in dict.fromkeys(kind(c) for c in claims):
            members = [y[c] for c in claims if kind(c) == group]
            middle = (min(members) + max(members)) / 2
            ax.text(0.012, middle, group, transform=at_left, fontsize=7.5, style="italic", color="#555555", va="center")
        ax.set_xlim(-0.03, 1.03)
        ax.set_ylim(-0.6, len(claims) - 0.4)
        label = "P(claimed order holds), 95% bootstrap CI; 0.5 = no effect, claimed direction to the right"
        if verdicts.moved(data).any():
            label += (
                f"\n{verdicts.MOVED_MARK} the verdict moved in a replicate "
                "(the same seeds on another CPU, or other seeds)"
            )
        ax.set_xlabel(label)
        ax.grid(True, axis="x", linewidth=0.5, alpha=0.4)
        ax.legend(loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=columns, frameon=False, fontsize=8)
        fig.suptitle("The paper's claims across regimes (attention vs baseline critic)", fontsize=11, y=0.995)
    return fig
