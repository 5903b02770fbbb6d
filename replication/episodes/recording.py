"""Rerun recordings (``.rrd``) of a trained policy's evaluation episodes (DESIGN §8).

One file holds K deterministic-policy episodes on the fixed held-out env seeds
(``train.eval_env_seeds(K)``), each under its own entity path ``episode_<k>/`` (k = 0..K-1, the index
into those seeds). World coordinates are the env's own pixels: x to the right, y *down* (image-like,
as the env's ``draw_frame`` and the paper's Fig. 1 are drawn); rerun's 2-D view uses the same convention.
UAVs and attention heads are numbered from 1 in entity names (``uav_1`` is the red UAV, row 0 of the env).

Everything logged at ``step`` t describes transition t: the action a_t taken from state s_{t-1}, the
reward r_t and the resulting state s_t (t = 1..T, T = the episode's steps). The start state s_0 is
logged as static start markers, and every trail begins there.

Entities of episode k (``E = episode_<k>``):

* ``E/world/boundary`` (static Boxes2D): the world rectangle, 0..W x 0..H.
* ``E/world/obstacles``, ``E/world/target`` (static Points2D with world radii, grey / green).
* ``E/world/start`` (static Points2D): each UAV's start position.
* ``E/world/uav_<i>/position`` (Points2D, UAV colour), ``E/world/uav_<i>/trail`` (LineStrips2D: the path
  s_0..s_t), ``E/world/uav_<i>/heading`` (Arrows2D: heading, length ``HEADING_STEPS`` x speed).
* ``E/world/attention/head_<h>`` (attention variant only; LineStrips2D): one segment per ordered pair
  from UAV i (query, its colour) to UAV j, width ``ATTENTION_MAX_RADIUS`` x weight, offset sideways so
  i->j and j->i and the heads do not overlap.
* ``E/reward/team`` (the env's scalar reward, after the divisor), ``E/reward/return`` (its running sum),
  ``E/reward/uav_<i>/<term>`` (every term of ``rewards.TERM_NAMES``, before the divisor): Scalars.
* ``E/attention/head_<h>/uav_<i>/uav_<j>`` (attention variant only; Scalars): the weight query UAV i
  puts on UAV j in head h, from ``critic(o_{t-1}, a_t, need_weights=True)`` of the *online* critic,
  twin 0 (the twins are trained alike; twin 0 is shown and the weights of twin 1 are not recorded).
* ``E/events`` (TextLog): the episode's env seed at step 0; UAVs reaching the target; near collisions
  (first step of each stretch where a UAV's edge-to-edge gap to an obstacle or UAV is below ``NEAR_GAP_PX``);
  collisions (which UAV hit which obstacle or UAV); timeout; the outcome and return at the last step.

The recording id is derived from the model file's bytes, the config's ``env`` section and the episode
count, so re-recording the same model the same way gives the same id (the ``.rrd`` bytes still differ:
rerun's row ids are time-based).
"""

from __future__ import annotations

import hashlib
import math
import uuid
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from replication.config import config_hash
from replication.episodes.traces import (
    EpisodeTrace,
    attention_weights,
    edge_gaps,
    inside_target,
    load_run,
    nearest_gaps,
    trace_episode,
)
from replication.errors import RecordError
from replication.learn.train import eval_env_seeds
from replication.outputs import atomic_path
from replication.world import rewards
from replication.world.rendering import NEAR_GAP_PX, OBSTACLE_COLOR, TARGET_COLOR, UAV_COLORS

APPLICATION_ID = "replication_multi_uav"
HEADING_STEPS = 2.0  # heading arrow length = this many steps of travel at the current speed (px)
ATTENTION_MAX_RADIUS = 5.0  # half-width (px) of an attention line at weight 1
ATTENTION_OFFSET = 4.0  # sideways offset (px) per head of the attention lines
TRAIL_RADIUS = 1.5
BOUNDARY_COLOR = (40, 40, 40)
_RECORDING_NAMESPACE = uuid.UUID("6f1c9a52-3d0e-4b8e-9d51-0c2f7a3e8b14")


def episode_events(params, trace: EpisodeTrace) -> list[tuple[int, str, str]]:
    """(step, level, text) of the episode's notable moments, in step order."""
    events = [(0, "INFO", f"start: env seed {trace.env_seed}, {len(trace.start_state)} UAVs")]
    gap_obs, gap_uav = edge_gaps(params, trace)
    inside = inside_target(trace)
    for i in range(inside.shape[1]):
        hits = np.flatnonzero(inside[:, i])
        if len(hits):
            events.append((int(hits[0]) + 1, "INFO", f"UAV {i + 1} reached the target"))
    nearest = nearest_gaps(params, trace)
    for i in range(nearest.shape[1]):
        close = nearest[:, i] < NEAR_GAP_PX
        for t in np.flatnonzero(close & ~np.concatenate(([False], close[:-1]))):  # first step of each close run
            if nearest[t, i] >= 0:
                what = _nearest_body(gap_obs[t, i], gap_uav[t, i])
                text = f"near collision: UAV {i + 1} is {nearest[t, i]:.1f} px from {what}"
                events.append((int(t) + 1, "WARN", text))
    last = trace.steps
    for i, j in zip(*np.nonzero(gap_obs[-1] < 0), strict=True):
        events.append((last, "ERROR", f"collision: UAV {i + 1} hit obstacle {j + 1}"))
    for i, j in zip(*np.nonzero(gap_uav[-1] < 0), strict=True):
        if i < j:
            events.append((last, "ERROR", f"collision: UAV {i + 1} and UAV {j + 1} collided"))
    if trace.outcome == "timeout":
        events.append((last, "WARN", f"timeout after {last} steps"))
    level = "INFO" if trace.outcome == "success" else "WARN" if trace.outcome == "timeout" else "ERROR"
    events.append((last, level, f"end: {trace.outcome} after {last} steps, return {trace.episode_return:.2f}"))
    return sorted(events, key=lambda e: e[0])


def _nearest_body(gap_obs: np.ndarray, gap_uav: np.ndarray) -> str:
    if len(gap_obs) and gap_obs.min() <= gap_uav.min():
        return f"obstacle {int(gap_obs.argmin()) + 1}"
    return f"UAV {int(gap_uav.argmin()) + 1}"


def _recording_id(model_path: Path, cfg: Mapping, episodes: int) -> str:
    """A UUID from the model's bytes, the env config and the episode count: the same inputs, the same id."""
    digest = hashlib.sha256(model_path.read_bytes()).hexdigest()
    return str(uuid.uuid5(_RECORDING_NAMESPACE, f"{digest}:{config_hash(cfg, ('env',))}:{episodes}"))


def _attention_segments(pos: np.ndarray, weights: np.ndarray, head: int, uav_radius: float):
    """Strips, radii and colours of one head's attention lines at one step (pos (N, 2), weights (N, N))."""
    strips, radii, colors = [], [], []
    n = len(pos)
    for i in range(n):
        for j in range(n):
            if i == j:
                continue
            d = pos[j] - pos[i]
            length = math.hypot(*d)
            if length < 1e-9:
                continue
            u = d / length
            normal = np.array([-u[1], u[0]]) * ATTENTION_OFFSET * (head + 1)
            start = pos[i] + u * uav_radius + normal
            end = pos[j] - u * uav_radius + normal
            strips.append([start, end])
            radii.append(ATTENTION_MAX_RADIUS * float(weights[i, j]))
            colors.append((*UAV_COLORS[i % len(UAV_COLORS)], 200))
    return strips, radii, colors


def _log_world(stream, rr, world: str, params, trace: EpisodeTrace, colors) -> None:
    """The static entities of an episode: boundary, obstacles, target and start positions."""
    n = len(colors)
    stream.log(
        f"{world}/boundary",
        rr.Boxes2D(mins=[0.0, 0.0], sizes=[params.world_width, params.world_height], colors=[BOUNDARY_COLOR]),
        static=True,
    )
    stream.log(
        f"{world}/obstacles",
        rr.Points2D(
            trace.obstacles[:, :2],
            radii=trace.obstacles[:, 2],
            colors=[OBSTACLE_COLOR],
            labels=[f"obstacle {m + 1}" for m in range(len(trace.obstacles))],
            draw_order=1.0,
        ),
        static=True,
    )
    stream.log(
        f"{world}/target",
        rr.Points2D(
            [trace.target[:2]], radii=[trace.target[2]], colors=[TARGET_COLOR], labels=["target"], draw_order=0.5
        ),
        static=True,
    )
    stream.log(
        f"{world}/start",
        rr.Points2D(
            trace.start_state[:, :2],
            radii=params.uav_radius / 2,
            colors=colors,
            labels=[f"UAV {i + 1} start" for i in range(n)],
            draw_order=2.0,
        ),
        static=True,
    )


def _log_uavs(stream, rr, world: str, params, trace: EpisodeTrace, t: int, colors) -> None:
    """Each UAV's position, trail and heading at step t."""
    positions = trace.positions
    for i, (x, y, v, psi) in enumerate(trace.states[t - 1]):
        uav = f"{world}/uav_{i + 1}"
        stream.log(
            f"{uav}/position",
            rr.Points2D([[x, y]], radii=params.uav_radius, colors=[colors[i]], labels=[f"UAV {i + 1}"], draw_order=5.0),
        )
        stream.log(
            f"{uav}/trail",
            rr.LineStrips2D([positions[: t + 1, i]], radii=TRAIL_RADIUS, colors=[colors[i]], draw_order=3.0),
        )
        vector = HEADING_STEPS * v * np.array([math.cos(psi), math.sin(psi)])
        stream.log(
            f"{uav}/heading",
            rr.Arrows2D(vectors=[vector], origins=[[x, y]], radii=1.5, colors=[colors[i]], draw_order=6.0),
        )


def _log_steps(stream, rr, world: str, params, trace: EpisodeTrace, weights: np.ndarray | None, colors) -> None:
    """The world at every step: UAVs and (attention variant) the attention lines."""
    for t in range(1, trace.steps + 1):
        stream.set_time("step", sequence=t)
        _log_uavs(stream, rr, world, params, trace, t, colors)
        if weights is not None:
            state = trace.states[t - 1]
            for h in range(weights.shape[1]):
                strips, radii, strip_colors = _attention_segments(state[:, :2], weights[t - 1, h], h, params.uav_radius)
                stream.log(
                    f"{world}/attention/head_{h + 1}",
                    rr.LineStrips2D(strips, radii=radii, colors=strip_colors, draw_order=4.0),
                )


def _log_series(stream, rr, prefix: str, trace: EpisodeTrace, weights: np.ndarray | None, colors) -> None:
    """Reward terms, team reward, return and (attention variant) attention weights as time series."""
    n = len(colors)
    steps = rr.TimeColumn("step", sequence=np.arange(1, trace.steps + 1))

    def series(path: str, values: np.ndarray, color, name: str) -> None:
        stream.log(path, rr.SeriesLines(colors=[color], names=[name]), static=True)
        stream.send_columns(path, indexes=[steps], columns=rr.Scalars.columns(scalars=np.asarray(values, float)))

    series(f"{prefix}/reward/team", trace.team_reward, (30, 30, 30), "team reward")
    series(f"{prefix}/reward/return", np.cumsum(trace.team_reward), (120, 60, 160), "return")
    for i in range(n):
        for name in rewards.TERM_NAMES:
            series(f"{prefix}/reward/uav_{i + 1}/{name}", trace.terms[name][:, i], colors[i], f"UAV {i + 1} {name}")
    if weights is not None:
        for h in range(weights.shape[1]):
            for i in range(n):
                for j in range(n):
                    if i != j:
                        series(
                            f"{prefix}/attention/head_{h + 1}/uav_{i + 1}/uav_{j + 1}",
                            weights[:, h, i, j],
                            colors[j],
                            f"head {h + 1}: UAV {i + 1} -> UAV {j + 1}",
                        )


def _log_episode(stream, rr, prefix: str, params, trace: EpisodeTrace, weights: np.ndarray | None) -> None:
    n = trace.start_state.shape[0]
    colors = [UAV_COLORS[i % len(UAV_COLORS)] for i in range(n)]
    world = f"{prefix}/world"
    _log_world(stream, rr, world, params, trace, colors)
    _log_steps(stream, rr, world, params, trace, weights, colors)
    _log_series(stream, rr, prefix, trace, weights, colors)
    for step, level, text in episode_events(params, trace):
        stream.set_time("step", sequence=step)
        stream.log(f"{prefix}/events", rr.TextLog(text, level=level))


def _blueprint(rrb, params, episodes: int, attention: bool):
    tabs = []
    for k in range(episodes):
        prefix = f"/episode_{k}"
        series = [
            rrb.TimeSeriesView(
                origin=f"{prefix}/reward",
                contents=[f"{prefix}/reward/team", f"{prefix}/reward/return"],
                name="team reward and return",
            ),
            rrb.Tabs(
                *(
                    rrb.TimeSeriesView(origin=f"{prefix}/reward/uav_{i + 1}", name=f"UAV {i + 1} reward terms")
                    for i in range(params.n_uavs)
                )
            ),
        ]
        if attention:
            series.append(rrb.TimeSeriesView(origin=f"{prefix}/attention", name="attention weights (twin 0)"))
        series.append(rrb.TextLogView(origin=f"{prefix}/events", name="events"))
        world = rrb.Spatial2DView(
            origin=f"{prefix}/world",
            name=f"episode {k}: world (y down)",
            visual_bounds=rrb.VisualBounds2D(x_range=[0.0, params.world_width], y_range=[0.0, params.world_height]),
            background=(255, 255, 255),
        )
        tabs.append(rrb.Horizontal(world, rrb.Vertical(*series), column_shares=[3, 2], name=f"episode {k}"))
    return rrb.Blueprint(rrb.Tabs(*tabs, active_tab=0), rrb.TimePanel(timeline="step"), collapse_panels=False)


def record(
    cfg: Mapping, run_dir: str | Path, out: str | Path, episodes: int | None = None, variant: str | None = None
) -> dict:
    """Record ``episodes`` (default config ``record.episodes``) evaluation episodes of a run into ``out``."""
    import rerun as rr
    import rerun.blueprint as rrb

    episodes = int(cfg["record"]["episodes"] if episodes is None else episodes)
    if episodes < 1:
        raise RecordError(f"--episodes: got {episodes}, expected at least 1")
    run = load_run(cfg, run_dir, variant)
    seeds = eval_env_seeds(episodes)
    traces = [trace_episode(run.agent, run.env, s) for s in seeds]
    weights = [attention_weights(run.agent, tr) for tr in traces]
    attention = run.agent.variant == "attention"
    recording_id = _recording_id(run.model_path, cfg, episodes)
    out = Path(out)
    with atomic_path(out) as tmp:
        stream = rr.RecordingStream(APPLICATION_ID, recording_id=recording_id, send_properties=False)
        try:
            stream.set_log_time_enabled(False)
            stream.set_log_tick_enabled(False)
            stream.save(tmp, default_blueprint=_blueprint(rrb, run.params, episodes, attention))
            stream.send_recording_name(f"{run.agent.variant} {Path(run_dir).name}: {episodes} evaluation episodes")
            for k, (trace, w) in enumerate(zip(traces, weights, strict=True)):
                _log_episode(stream, rr, f"episode_{k}", run.params, trace, w)
            stream.flush()
        finally:
            stream.disconnect()  # closes the file sink and writes the footer before the rename
    return {
        "variant": run.agent.variant,
        "recording_id": recording_id,
        "episodes": [{"env_seed": t.env_seed, "steps": t.steps, "outcome": t.outcome} for t in traces],
    }
