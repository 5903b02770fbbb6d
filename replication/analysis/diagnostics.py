"""Learning diagnostics over training: what the critic believes and how the agents fly, per variant.

Read from each run's ``diagnostics.csv``: the mean Q of the critic's batches (a Q far above what an episode
returns is overestimation), the actor's mean log-probability (rising toward its ceiling is entropy collapse;
staying low is a policy that never commits), the share of UAV-steps touching a wall (wall-riding) and the mean
|action| per component (saturated turn commands, a speed pinned at a bound). Binned like Figs. 3-4.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib
import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from replication.analysis import stats
from replication.analysis.by_run import variants_in
from replication.analysis.curves import OTHER_COLORS, STYLES
from replication.contracts import DIAGNOSTIC_COLUMNS, DIAGNOSTICS_FILE
from replication.errors import RunFileError
from replication.outputs import DPI, FIGURE_RC

PANELS = (
    ("q_mean", "mean Q of the critic's batches"),
    ("log_prob_mean", "mean log-probability of the actor's actions"),
    ("wall_share", "share of UAV-steps touching a wall"),
    ("action_abs_0", "mean |action|: speed change"),
    ("action_abs_1", "mean |action|: turn rate"),
)


def load(run_dirs: Sequence[str | Path]) -> pd.DataFrame:
    """Every run's diagnostics.csv, concatenated (one row per training episode)."""
    frames = []
    for run_dir in run_dirs:
        path = Path(run_dir) / DIAGNOSTICS_FILE
        if not path.is_file():
            raise RunFileError(f"{path}: file is missing")
        frame = pd.read_csv(path)
        missing = [c for c in [*DIAGNOSTIC_COLUMNS, *(p for p, _ in PANELS)] if c not in frame.columns]
        if missing:
            raise RunFileError(f"{path}: missing column(s) {', '.join(missing)}")
        frames.append(frame)
    return pd.concat(frames, ignore_index=True)


def _binned(frame: pd.DataFrame, variant: str, column: str, stats_cfg: Mapping):
    wide = frame[frame["variant"] == variant].pivot(index="seed", columns="episode", values=column).sort_index()
    ends, binned = stats.bin_episodes(wide.to_numpy(dtype=float), stats_cfg["bin_episodes"])
    with np.errstate(invalid="ignore"):  # warm-up episodes hold no updates: NaN Q and log-probability
        mean = np.nanmean(binned, axis=0) if np.isfinite(binned).any() else binned.mean(axis=0)
    return ends, mean, len(wide)


SOURCE_COLUMNS = ["panel", "variant", "x", "y", "n"]


def source_data(frame: pd.DataFrame, stats_cfg: Mapping, order: Sequence[str] = ()) -> pd.DataFrame:
    """What the figure plots: per panel (a diagnostics column) and variant, the binned mean over seeds."""
    rows = []
    for column, _ in PANELS:
        for variant in variants_in(frame, order):
            ends, mean, n = _binned(frame, variant, column, stats_cfg)
            rows += [
                {"panel": column, "variant": variant, "x": x, "y": y, "n": n} for x, y in zip(ends, mean, strict=True)
            ]
    return pd.DataFrame(rows, columns=SOURCE_COLUMNS)


def draw(source: pd.DataFrame) -> Figure:
    """One panel per diagnostic, one line per variant, from the source data alone."""
    with matplotlib.rc_context(FIGURE_RC):
        fig = Figure(figsize=(11.0, 6.4), dpi=DPI)
        FigureCanvasAgg(fig)
        axes = fig.subplots(2, 3).ravel()
        for ax, (column, title) in zip(axes, PANELS, strict=False):
            panel = source[source["panel"] == column]
            for k, (variant, part) in enumerate(panel.groupby("variant", sort=False)):
                style = STYLES.get(variant) or {"color": OTHER_COLORS[k % 4], "linestyle": ":", "label": variant}
                ax.plot(
                    part["x"].to_numpy(dtype=np.int64),
                    part["y"].to_numpy(dtype=float),
                    color=style["color"],
                    linestyle=style["linestyle"],
                    label=f"{style['label']} (n={int(part['n'].iloc[0])})",
                )
            ax.set_title(title, fontsize=9)
            ax.grid(True, linewidth=0.5, alpha=0.4)
        axes[-1].axis("off")
        handles, labels = axes[0].get_legend_handles_labels()
        axes[-1].legend(handles, labels, loc="center", frameon=False)
        for ax in axes[3:5]:
            ax.set_xlabel("training episode (end of bin)")
        fig.suptitle("Learning diagnostics per training episode (mean over seeds)", fontsize=12)
        fig.tight_layout()
    return fig
