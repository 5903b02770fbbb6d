"""Figures of one evaluation episode of a trained run: the world with its trajectories (Fig. 1) and the
attention critic's weights along the episode.

Both roll the deterministic policy on a fixed held-out env seed (``train.eval_env_seeds``, the first by
default), with the same code as the ``record`` command (``replication.episodes.traces``), and write byte-identical
PNG and SVG files for identical inputs: Agg canvas (a bare ``Figure``, no pyplot state), no software or
date metadata, a fixed SVG hash salt.

World coordinates are the env's pixels with y pointing *down*, as the env draws its frames.

Attention figure: rows are the query UAV i, columns the heads; each panel shows the weight UAV i puts on
each other UAV j (line in UAV j's colour) at every step t, from ``critic(o_{t-1}, a_t, need_weights=True)``
of the online critic, twin 0 (as in the recording). Vertical markers: near-collision steps of UAV i
(its edge-to-edge gap to an obstacle or another UAV below ``NEAR_GAP_PX``; shaded), the first step a
UAV is inside the target circle (green dashed), and a collision ending the episode (black).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from replication import source_data
from replication.errors import ModelError, RecordError
from replication.outputs import save_figure
from replication.world.rendering import NEAR_GAP_PX, OBSTACLE_COLOR, TARGET_COLOR, UAV_COLORS

if TYPE_CHECKING:  # the drawing from source data (the redraw) needs no torch; rolling a policy imports it
    from replication.episodes.traces import EpisodeTrace, LoadedRun

_RC = {  # while drawing; saving uses replication.outputs.save_figure (fixed SVG hash salt, no metadata)
    "font.size": 9,
    "axes.titlesize": 9,
    "legend.fontsize": 8,
    "path.simplify": False,
}


def _rgb(color) -> tuple[float, float, float]:
    return tuple(c / 255.0 for c in color[:3])


def _episode(cfg: Mapping, run_dir, episode: int, variant: str | None, needs_attention: bool = False):
    """The run (its model loaded) and its deterministic policy's trace on held-out env seed ``episode``."""
    from replication.episodes.traces import load_run, trace_episode
    from replication.learn.train import eval_env_seeds

    if episode < 0:
        raise RecordError(f"--episode: got {episode}, expected an index >= 0 into the held-out env seeds")
    run = load_run(cfg, run_dir, variant)
    if needs_attention and run.agent.variant != "attention":
        raise ModelError(
            f"model file {run.model_path} is a {run.agent.variant!r} model: its critic has no attention weights; "
            "the attention figure needs an attention-variant run"
        )
    env_seed = eval_env_seeds(episode + 1)[episode]
    return run, trace_episode(run.agent, run.env, env_seed)


def episode_figure(
    cfg: Mapping,
    run_dir: str | Path,
    out_png: str | Path | None,
    out_svg: str | Path | None,
    episode: int = 0,
    variant: str | None = None,
    out_source: str | Path | None = None,
) -> dict:
    """Fig. 1: the world of one evaluation episode with the trained policy's UAV trajectories."""
    run, trace = _episode(cfg, run_dir, episode, variant)
    source = source_data.through(episode_source(run, trace), out_source, EPISODE_COLUMNS)
    save_figure(draw_episode(source), out_png, out_svg)
    return {"env_seed": trace.env_seed, "steps": trace.steps, "outcome": trace.outcome}


EPISODE_COLUMNS = ["element", "i", "t", "x", "y", "r", "text"]


def episode_source(run: LoadedRun, trace: EpisodeTrace) -> pd.DataFrame:
    """What Fig. 1 plots: the world (width, height, UAV radius), the obstacles and the target (x, y, r), each
    UAV's path (its positions s_0..s_T) and final heading (in r), and the episode's labels."""
    p = run.params
    rows = [
        {"element": "world", "x": p.world_width, "y": p.world_height, "r": p.uav_radius},
        *({"element": "obstacle", "i": m, "x": ox, "y": oy, "r": r} for m, (ox, oy, r) in enumerate(trace.obstacles)),
        {"element": "target", "x": trace.target[0], "y": trace.target[1], "r": trace.target[2]},
        {"element": "variant", "text": run.agent.variant},
        {"element": "outcome", "i": trace.env_seed, "t": trace.steps, "r": trace.episode_return, "text": trace.outcome},
    ]
    positions = trace.positions
    for i in range(positions.shape[1]):
        rows += [{"element": "path", "i": i, "t": t, "x": x, "y": y} for t, (x, y) in enumerate(positions[:, i])]
        rows.append({"element": "heading", "i": i, "r": trace.states[-1, i, 3]})
    return pd.DataFrame(rows, columns=EPISODE_COLUMNS)


def _draw_world(ax, source: pd.DataFrame) -> None:
    """The world rectangle, the numbered obstacles and the target."""
    from matplotlib.patches import Circle, Rectangle

    world = _one(source, "world")
    ax.add_patch(Rectangle((0, 0), world.x, world.y, facecolor="white", edgecolor="0.2", lw=1.0, zorder=0))
    for m, row in enumerate(_rows(source, "obstacle").itertuples()):
        ax.add_patch(Circle((row.x, row.y), row.r, facecolor=_rgb(OBSTACLE_COLOR), edgecolor="0.35", lw=0.6, zorder=2))
        ax.annotate(str(m + 1), (row.x, row.y), ha="center", va="center", fontsize=7, color="white", zorder=3)
    target = _one(source, "target")
    ax.add_patch(
        Circle(
            (target.x, target.y),
            target.r,
            facecolor=(*_rgb(TARGET_COLOR), 0.35),
            edgecolor=_rgb(TARGET_COLOR),
            lw=1.5,
            zorder=1,
        )
    )


def _rows(source: pd.DataFrame, element: str) -> pd.DataFrame:
    return source[source["element"] == element]


def _one(source: pd.DataFrame, element: str):
    return next(_rows(source, element).itertuples())


def _draw_paths(ax, source: pd.DataFrame) -> list:
    """Each UAV's path from its start (hollow) to its end (filled, with a heading arrow); its legend handles."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle

    radius = _one(source, "world").r
    paths, headings = _rows(source, "path"), _rows(source, "heading").set_index("i")["r"]
    handles = []
    for i, part in paths.groupby("i", sort=True):
        i = int(i)
        color = _rgb(UAV_COLORS[i % len(UAV_COLORS)])
        xy = part[["x", "y"]].to_numpy(dtype=float)
        ax.plot(xy[:, 0], xy[:, 1], color=color, lw=1.4, zorder=4)
        ax.add_patch(Circle(xy[0], radius, facecolor="white", edgecolor=color, lw=1.4, zorder=5))
        ax.add_patch(Circle(xy[-1], radius, facecolor=color, edgecolor="black", lw=0.6, zorder=6))
        psi = headings[i]
        ax.annotate(
            "",
            xy=xy[-1] + 2.5 * radius * np.array([np.cos(psi), np.sin(psi)]),
            xytext=xy[-1],
            arrowprops={"arrowstyle": "-|>", "color": color, "lw": 1.2},
            zorder=7,
        )
        handles.append(Line2D([], [], color=color, lw=1.4, marker="o", markersize=6, label=f"UAV {i + 1}"))
    target = {"mfc": (*_rgb(TARGET_COLOR), 0.35), "mec": _rgb(TARGET_COLOR)}
    return handles + [
        Line2D([], [], ls="", marker="o", markersize=5, mfc="white", mec="0.3", label="start"),
        Line2D([], [], ls="", marker="o", markersize=11, label="target", **target),
        Line2D([], [], ls="", marker="o", markersize=8, mfc=_rgb(OBSTACLE_COLOR), mec="0.35", label="obstacle"),
    ]


def draw_episode(source: pd.DataFrame):
    """The matplotlib ``Figure`` of ``episode_figure``, from its source data alone."""
    from matplotlib import rc_context
    from matplotlib.figure import Figure

    world, episode = _one(source, "world"), _one(source, "outcome")
    with rc_context(_RC):
        fig = Figure(figsize=(8.0, 6.6))
        ax = fig.subplots()
        _draw_world(ax, source)
        handles = _draw_paths(ax, source)
        ax.set_xlim(0, world.x)
        ax.set_ylim(world.y, 0)  # y down, as the env draws its frames
        ax.set_aspect("equal")
        ax.set_xlabel("x (px)")
        ax.set_ylabel("y (px, pointing down)")
        ax.set_title(
            f"{_one(source, 'variant').text} policy, held-out env seed {int(episode.i)}: "
            f"{episode.text.replace('_', ' ')} after {int(episode.t)} steps (return {episode.r:.1f})"
        )
        ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.09), ncol=len(handles), frameon=False)
        fig.tight_layout()
    return fig


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(first, last) index of each run of True values."""
    edges = np.diff(np.concatenate(([0], mask.astype(np.int8), [0])))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1, strict=True))


def attention_figure(
    cfg: Mapping,
    run_dir: str | Path,
    out_png: str | Path | None,
    out_svg: str | Path | None,
    episode: int = 0,
    out_source: str | Path | None = None,
) -> dict:
    """How each UAV's attention over the others changes along one evaluation episode, per head."""
    run, trace = _episode(cfg, run_dir, episode, None, needs_attention=True)
    source = source_data.through(attention_source(run, trace), out_source, ATTENTION_COLUMNS)
    save_figure(draw_attention(source), out_png, out_svg)
    heads = run.agent.params.attention_heads
    return {"env_seed": trace.env_seed, "steps": trace.steps, "outcome": trace.outcome, "heads": heads}


def _attention_panel(ax, weights: np.ndarray, i: int, near: list, marks: tuple) -> None:
    """One panel: UAV i's weights (one head, (T, N, N)) on each other UAV, over the episode's markers."""
    n_steps, n, _ = weights.shape
    steps = np.arange(1, n_steps + 1)
    reached, collided = marks
    for first, last in near:
        ax.axvspan(steps[first] - 0.5, steps[last] + 0.5, color="0.85", lw=0, zorder=0)
    if len(reached):
        ax.axvline(steps[reached[0]], color=_rgb(TARGET_COLOR), ls="--", lw=1.2, zorder=2.5)
    if collided:
        ax.axvline(steps[-1], color="black", lw=1.2, zorder=2.5)
    for j in range(n):
        if j != i:
            ax.plot(
                steps,
                weights[:, i, j],
                color=_rgb(UAV_COLORS[j % len(UAV_COLORS)]),
                lw=1.3,
                marker="." if n_steps < 30 else None,
                zorder=3,
            )
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlim(0.5, n_steps + 0.5)
    ax.grid(True, color="0.92", lw=0.5)


def _attention_legend(fig, n: int) -> None:
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles = [
        Line2D([], [], color=_rgb(UAV_COLORS[j % len(UAV_COLORS)]), lw=1.3, label=f"weight on UAV {j + 1}")
        for j in range(n)
    ]
    handles.append(Patch(color="0.85", label=f"near collision (gap < {NEAR_GAP_PX:g} px)"))
    handles.append(Line2D([], [], color=_rgb(TARGET_COLOR), ls="--", lw=1.2, label="target reached"))
    handles.append(Line2D([], [], color="black", lw=1.2, label="collision"))
    fig.legend(handles=handles, loc="lower center", ncol=3, frameon=False)


ATTENTION_COLUMNS = ["element", "step", "head", "i", "j", "value", "text"]


def attention_source(run: LoadedRun, trace: EpisodeTrace) -> pd.DataFrame:
    """What the attention figure plots: UAV i's weight on UAV j per head and step (``weight``), each UAV's nearest
    edge-to-edge gap per step (``gap``: the near-collision shading), the steps a UAV is inside the target
    (``reached``), and the episode's labels (``episode``: env seed in ``value``, outcome in ``text``)."""
    from replication.episodes.traces import attention_weights, inside_target, nearest_gaps

    weights = attention_weights(run.agent, trace)  # (T, heads, N, N)
    n_steps, heads, n, _ = weights.shape
    rows = [{"element": "episode", "value": trace.env_seed, "text": trace.outcome}]
    rows += [
        {"element": "weight", "step": t + 1, "head": h, "i": i, "j": j, "value": weights[t, h, i, j]}
        for h in range(heads)
        for i in range(n)
        for j in range(n)
        if j != i
        for t in range(n_steps)
    ]
    nearest = nearest_gaps(run.params, trace)  # (T, N)
    rows += [
        {"element": "gap", "step": t + 1, "i": i, "value": nearest[t, i]} for i in range(n) for t in range(n_steps)
    ]
    rows += [{"element": "reached", "step": t + 1} for t in np.flatnonzero(inside_target(trace).any(axis=1))]
    return pd.DataFrame(rows, columns=ATTENTION_COLUMNS)


def draw_attention(source: pd.DataFrame):
    """The matplotlib ``Figure`` of ``attention_figure``, from its source data alone."""
    from matplotlib import rc_context
    from matplotlib.figure import Figure

    episode = _one(source, "episode")
    gaps = _rows(source, "gap")
    n_steps, n = int(gaps["step"].max()), int(gaps["i"].max()) + 1
    weight_rows = _rows(source, "weight")
    heads = int(weight_rows["head"].max()) + 1
    weights = np.zeros((n_steps, heads, n, n))
    index = [weight_rows[c].to_numpy(dtype=np.int64) for c in ("step", "head", "i", "j")]
    weights[index[0] - 1, index[1], index[2], index[3]] = weight_rows["value"].to_numpy(dtype=float)
    nearest = np.zeros((n_steps, n))
    nearest[gaps["step"].to_numpy(dtype=np.int64) - 1, gaps["i"].to_numpy(dtype=np.int64)] = gaps["value"].to_numpy(
        dtype=float
    )
    reached = _rows(source, "reached")["step"].to_numpy(dtype=np.int64) - 1
    marks = (reached, episode.text.startswith("collision"))
    with rc_context(_RC):
        fig = Figure(figsize=(3.6 * heads + 0.6, 2.0 * n + 0.9))
        axes = fig.subplots(n, heads, sharex=True, sharey=True, squeeze=False)
        for i in range(n):
            near = _runs(nearest[:, i] < NEAR_GAP_PX)
            for h in range(heads):
                ax = axes[i, h]
                _attention_panel(ax, weights[:, h], i, near, marks)
                if i == 0:
                    ax.set_title(f"head {h + 1}")
                if h == 0:
                    ax.set_ylabel(f"UAV {i + 1} attends to", color=_rgb(UAV_COLORS[i % len(UAV_COLORS)]))
                if i == n - 1:
                    ax.set_xlabel("step")
        _attention_legend(fig, n)
        fig.suptitle(
            f"Attention critic weights (twin 0), held-out env seed {int(episode.value)}\n"
            f"{episode.text.replace('_', ' ')} after {n_steps} steps"
        )
        fig.tight_layout(rect=(0, 0.07, 1, 1))
    return fig
