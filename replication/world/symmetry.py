"""The world's exact mirror symmetries, as affine maps of observation rows and actions (``sac.critic_mirror``).

The world is a rectangle and its dynamics, layouts and rewards do not tell left from right: reflecting it across
its horizontal or vertical centre line maps a trajectory to a trajectory with the same rewards. On an observation
row (``MultiUAVEnv``'s layout) a reflection is obs' = offset + sign * obs per column: the own position and heading
reflect, and every "left" coordinate, the others' relative headings' sines and the turn action change sign.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from replication.world.params import EnvParams


class Mirror(NamedTuple):
    """obs' = obs_offset + obs_sign * obs for every agent's row; action' = act_sign * action."""

    obs_offset: np.ndarray  # (obs_dim,)
    obs_sign: np.ndarray  # (obs_dim,)
    act_sign: np.ndarray  # (act_dim,)


OWN_X, OWN_Y, OWN_COS, OWN_SIN = 0, 1, 3, 4
TURN = 1  # the action column that turns


def _reflection(params: EnvParams, across_horizontal: bool) -> Mirror:
    """y -> H - y (``across_horizontal``) or x -> W - x, for ``params``'s observation layout and frame."""
    n, m = params.n_uavs, params.n_obstacles
    obs_dim = 5 + 3 + 3 * m + 4 * (n - 1)
    offset, sign = np.zeros(obs_dim), np.ones(obs_dim)
    # own block [x/W, y/H, v, cos psi, sin psi]: psi -> -psi (horizontal line) or pi - psi (vertical line)
    flipped_position, flipped_trig = (OWN_Y, OWN_SIN) if across_horizontal else (OWN_X, OWN_COS)
    offset[flipped_position], sign[flipped_position], sign[flipped_trig] = 1.0, -1.0, -1.0
    # offset pairs: the target, the M obstacles, the N-1 others; then the others' headings
    pairs = np.r_[5, 8 + 2 * np.arange(m), 8 + 3 * m + 2 * np.arange(n - 1)]
    headings = 8 + 3 * m + 2 * (n - 1) + 2 * np.arange(n - 1)
    if params.observation_frame == "heading":  # (forward, left): a reflection flips handedness, left changes sign
        sign[pairs + 1] = -1.0
        sign[headings + 1] = -1.0  # sin of the relative heading
    else:  # world frame: (dx/W, dy/H) and the others' absolute (cos, sin), reflected like the own block
        sign[pairs + (1 if across_horizontal else 0)] = -1.0
        sign[headings + (1 if across_horizontal else 0)] = -1.0
    act_sign = np.ones(2)
    act_sign[TURN] = -1.0
    return Mirror(offset.astype(np.float32), sign.astype(np.float32), act_sign.astype(np.float32))


def mirrors(params: EnvParams) -> list[Mirror]:
    """The three non-trivial symmetries: across the horizontal line, the vertical one, and both (a half turn)."""
    h, v = _reflection(params, True), _reflection(params, False)
    both = Mirror(h.obs_offset + h.obs_sign * v.obs_offset, h.obs_sign * v.obs_sign, h.act_sign * v.act_sign)
    return [h, v, both]


def reflect_layout(layout: dict, params: EnvParams, across_horizontal: bool) -> dict:
    """A layout (``MultiUAVEnv.layout``) reflected as ``_reflection`` reflects observations: for tests and users."""
    size = params.world_height if across_horizontal else params.world_width
    axis = 1 if across_horizontal else 0
    out = {k: np.array(v, dtype=float) for k, v in layout.items()}
    for key in ("target", "obstacles", "uavs"):
        out[key][..., axis] = size - out[key][..., axis]
    heading = out["uavs"][:, 3]
    out["uavs"][:, 3] = -heading if across_horizontal else np.pi - heading
    return out
