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

import numpy as np

from replication.episodes.traces import (
    NEAR_GAP_PX,
    EpisodeTrace,
    LoadedRun,
    attention_weights,
    inside_target,
    load_run,
    nearest_gaps,
    trace_episode,
)
from replication.errors import ModelError, RecordError
from replication.learn.train import eval_env_seeds
from replication.outputs import save_figure
from replication.world.env import OBSTACLE_COLOR, TARGET_COLOR, UAV_COLORS

_RC = {  # while drawing; saving uses replication.outputs.save_figure (fixed SVG hash salt, no metadata)
    "font.size": 9,
    "axes.titlesize": 9,
    "legend.fontsize": 8,
    "path.simplify": False,
}


def _rgb(color) -> tuple[float, float, float]:
    return tuple(c / 255.0 for c in color[:3])


def _episode(cfg: Mapping, run_dir, episode: int, variant: str | None, needs_attention: bool = False):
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
) -> dict:
    """Fig. 1: the world of one evaluation episode with the trained policy's UAV trajectories."""
    run, trace = _episode(cfg, run_dir, episode, variant)
    save_figure(draw_episode(run, trace), out_png, out_svg)
    return {"env_seed": trace.env_seed, "steps": trace.steps, "outcome": trace.outcome}


def _draw_world(ax, p, trace: EpisodeTrace) -> None:
    """The world rectangle, the numbered obstacles and the target."""
    from matplotlib.patches import Circle, Rectangle

    ax.add_patch(Rectangle((0, 0), p.world_width, p.world_height, facecolor="white", edgecolor="0.2", lw=1.0, zorder=0))
    for m, (ox, oy, r) in enumerate(trace.obstacles):
        ax.add_patch(Circle((ox, oy), r, facecolor=_rgb(OBSTACLE_COLOR), edgecolor="0.35", lw=0.6, zorder=2))
        ax.annotate(str(m + 1), (ox, oy), ha="center", va="center", fontsize=7, color="white", zorder=3)
    tx, ty, tr = trace.target
    ax.add_patch(
        Circle((tx, ty), tr, facecolor=(*_rgb(TARGET_COLOR), 0.35), edgecolor=_rgb(TARGET_COLOR), lw=1.5, zorder=1)
    )


def _draw_paths(ax, p, trace: EpisodeTrace) -> list:
    """Each UAV's path from its start (hollow) to its end (filled, with a heading arrow); its legend handles."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle

    positions = trace.positions
    handles = []
    for i in range(positions.shape[1]):
        color = _rgb(UAV_COLORS[i % len(UAV_COLORS)])
        xy = positions[:, i]
        ax.plot(xy[:, 0], xy[:, 1], color=color, lw=1.4, zorder=4)
        ax.add_patch(Circle(xy[0], p.uav_radius, facecolor="white", edgecolor=color, lw=1.4, zorder=5))
        ax.add_patch(Circle(xy[-1], p.uav_radius, facecolor=color, edgecolor="black", lw=0.6, zorder=6))
        psi = trace.states[-1, i, 3]
        ax.annotate(
            "",
            xy=xy[-1] + 2.5 * p.uav_radius * np.array([np.cos(psi), np.sin(psi)]),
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


def draw_episode(run: LoadedRun, trace: EpisodeTrace):
    """The matplotlib ``Figure`` of ``episode_figure``."""
    from matplotlib import rc_context
    from matplotlib.figure import Figure

    p = run.params
    with rc_context(_RC):
        fig = Figure(figsize=(8.0, 6.6))
        ax = fig.subplots()
        _draw_world(ax, p, trace)
        handles = _draw_paths(ax, p, trace)
        ax.set_xlim(0, p.world_width)
        ax.set_ylim(p.world_height, 0)  # y down, as the env draws its frames
        ax.set_aspect("equal")
        ax.set_xlabel("x (px)")
        ax.set_ylabel("y (px, pointing down)")
        ax.set_title(
            f"{run.agent.variant} policy, held-out env seed {trace.env_seed}: "
            f"{trace.outcome.replace('_', ' ')} after {trace.steps} steps (return {trace.episode_return:.1f})"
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
) -> dict:
    """How each UAV's attention over the others changes along one evaluation episode, per head."""
    run, trace = _episode(cfg, run_dir, episode, None, needs_attention=True)
    fig = draw_attention(run, trace)
    save_figure(fig, out_png, out_svg)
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


def draw_attention(run: LoadedRun, trace: EpisodeTrace):
    """The matplotlib ``Figure`` of ``attention_figure``."""
    from matplotlib import rc_context
    from matplotlib.figure import Figure

    weights = attention_weights(run.agent, trace)  # (T, heads, N, N)
    _, heads, n, _ = weights.shape
    nearest = nearest_gaps(run.params, trace)  # (T, N)
    marks = (np.flatnonzero(inside_target(trace).any(axis=1)), trace.outcome.startswith("collision"))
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
            f"Attention critic weights (twin 0), held-out env seed {trace.env_seed}\n"
            f"{trace.outcome.replace('_', ' ')} after {trace.steps} steps"
        )
        fig.tight_layout(rect=(0, 0.07, 1, 1))
    return fig
