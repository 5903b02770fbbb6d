"""Reference controllers: hand-written policies that act on the same observation rows as the learned actor.

They tell a reader what "learned" means on this task: ``random`` is the warm-up's exploration distribution,
``straight`` turns toward the target and holds a cruise speed (no avoidance), ``scripted`` is a potential
field (pulled to the target, pushed away from obstacles, other UAVs and walls, slowing on hard turns). Each
maps observations (N, obs_dim) to actions (N, 2) in [-1, 1], reading only the values the actor sees (see
``MultiUAVEnv``'s observation layout); ``EnvParams`` gives the scales to turn them back into pixels.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from replication.world.params import EnvParams

Controller = Callable[[np.ndarray], np.ndarray]

CRUISE_SPEED = 20.0  # px/step: the reward's preferred speed v_opt
AVOID_RANGE = 60.0  # px of edge gap within which an obstacle or another UAV pushes
AVOID_GAIN = 2.5  # push at zero gap, relative to the unit pull of the target
WALL_RANGE = 40.0  # px from a wall within which it pushes
SLOW_TURN = 0.6  # rad: a heading error beyond this slows the UAV to turn tighter


class ObservationView:
    """Named slices of observation rows, in pixels, for one env's sizes (the layout of ``MultiUAVEnv``)."""

    def __init__(self, params: EnvParams):
        p = params
        self.params = p
        m, others = p.n_obstacles, p.n_uavs - 1
        self.scale = np.array([p.world_width, p.world_height])
        self.diagonal = math.hypot(p.world_width, p.world_height)
        self._obstacles = slice(8, 8 + 2 * m)
        self._gaps = slice(8 + 2 * m, 8 + 3 * m)
        self._others = slice(8 + 3 * m, 8 + 3 * m + 2 * others)
        self.m, self.others = m, others

    def position(self, obs):  # (N, 2) px
        return obs[:, 0:2] * self.scale

    def speed(self, obs):  # (N,) px/step
        p = self.params
        return p.speed_min + obs[:, 2] * (p.speed_max - p.speed_min)

    def heading(self, obs):  # (N,) rad
        return np.arctan2(obs[:, 4], obs[:, 3])

    def _world(self, obs, offsets):  # (N, K, 2) observed offsets -> px in the world frame
        if self.params.observation_frame == "world":
            return offsets * self.scale
        c, s = obs[:, 3, None], obs[:, 4, None]  # own heading: forward/left back to x/y
        forward, left = offsets[..., 0] * self.diagonal, offsets[..., 1] * self.diagonal
        return np.stack((c * forward - s * left, s * forward + c * left), axis=-1)

    def to_target(self, obs):  # (N, 2) px
        return self._world(obs, obs[:, None, 5:7])[:, 0]

    def to_obstacles(self, obs):  # (N, M, 2) px from the UAV to each obstacle centre
        return self._world(obs, obs[:, self._obstacles].reshape(len(obs), self.m, 2))

    def obstacle_gaps(self, obs):  # (N, M) px, edge to edge (capped at obstacle_gap_scale when that is set)
        scale = self.params.obstacle_gap_scale
        return obs[:, self._gaps] * (scale if scale > 0 else self.diagonal)

    def to_others(self, obs):  # (N, N-1, 2) px from the UAV to each other UAV
        return self._world(obs, obs[:, self._others].reshape(len(obs), self.others, 2))


def _steer(view: ObservationView, obs: np.ndarray, direction: np.ndarray, slow_on_turns: bool) -> np.ndarray:
    """Actions that turn each UAV toward ``direction`` (N, 2) and hold the cruise speed (lower on hard turns)."""
    p = view.params
    error = np.arctan2(direction[:, 1], direction[:, 0]) - view.heading(obs)
    error = (error + math.pi) % (2 * math.pi) - math.pi
    speed = np.full(len(obs), CRUISE_SPEED)
    if slow_on_turns:
        speed = np.where(np.abs(error) > SLOW_TURN, p.speed_min, speed)
    turn = error / p.max_turn_rate
    accelerate = (speed - view.speed(obs)) / p.max_speed_change
    return np.clip(np.stack([accelerate, turn], axis=1), -1.0, 1.0).astype(np.float32)


def _push(offsets: np.ndarray, gaps: np.ndarray) -> np.ndarray:
    """Sum of unit vectors away from bodies at ``offsets`` (N, K, 2), weighted by how far inside AVOID_RANGE."""
    weight = AVOID_GAIN * np.clip(1.0 - gaps / AVOID_RANGE, 0.0, None)
    away = -offsets / np.maximum(np.linalg.norm(offsets, axis=-1, keepdims=True), 1e-9)
    return (weight[..., None] * away).sum(axis=1)


def straight(params: EnvParams) -> Controller:
    """Turn toward the target at the cruise speed; no avoidance."""
    view = ObservationView(params)
    return lambda obs: _steer(view, obs, view.to_target(obs), slow_on_turns=False)


def scripted(params: EnvParams) -> Controller:
    """A potential field: unit pull to the target plus pushes from near obstacles, UAVs and walls."""
    view = ObservationView(params)
    p = params

    def act(obs: np.ndarray) -> np.ndarray:
        target = view.to_target(obs)
        pull = target / np.maximum(np.linalg.norm(target, axis=1, keepdims=True), 1e-9)
        others = view.to_others(obs)
        uav_gaps = np.linalg.norm(others, axis=-1) - 2 * p.uav_radius
        pos = view.position(obs)
        wall = np.zeros_like(pos)
        for axis, size in enumerate((p.world_width, p.world_height)):
            wall[:, axis] += np.clip(1.0 - (pos[:, axis] - p.uav_radius) / WALL_RANGE, 0.0, None)
            wall[:, axis] -= np.clip(1.0 - (size - p.uav_radius - pos[:, axis]) / WALL_RANGE, 0.0, None)
        push = _push(view.to_obstacles(obs), view.obstacle_gaps(obs)) + _push(others, uav_gaps)
        return _steer(view, obs, pull + push + wall, slow_on_turns=True)

    return act


def random(params: EnvParams, action_bias, rng: np.random.Generator) -> Controller:
    """The warm-up distribution: uniform in [-1, 1] plus ``action_bias``, clipped (ignores the observation)."""
    bias = np.asarray(action_bias, dtype=float)
    n = params.n_uavs
    return lambda obs: np.clip(rng.uniform(-1.0, 1.0, size=(n, len(bias))) + bias, -1.0, 1.0).astype(np.float32)
