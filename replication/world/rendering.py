"""How the world looks: the team's colours and the gap marked as a near collision (shared by the frames, the
recordings and the figures), and one frame drawn in the style of the paper's Fig. 1."""

from __future__ import annotations

import math

import numpy as np

from replication.world.params import EnvParams

# Red, yellow, blue as in the paper's Fig. 1, then five more for teams of up to 8 (none green or grey: the target
# and the obstacles).
UAV_COLORS = (
    (220, 40, 40),
    (235, 190, 20),
    (40, 90, 220),
    (150, 60, 190),
    (240, 120, 30),
    (30, 170, 170),
    (200, 80, 160),
    (110, 70, 30),
)
TARGET_COLOR = (60, 170, 70)
OBSTACLE_COLOR = (140, 140, 140)
NEAR_GAP_PX = 20.0  # near collision: edge-to-edge gap to an obstacle or UAV below two UAV radii (default 10 px)


def draw_frame(params: EnvParams, pos, heading, target, obstacles) -> np.ndarray:
    """An (H, W, 3) uint8 picture in the style of the paper's Fig. 1."""
    h, w = int(params.world_height), int(params.world_width)
    frame = np.full((h, w, 3), 255, dtype=np.uint8)
    ys, xs = np.ogrid[:h, :w]

    def disc(cx, cy, radius, color):
        frame[(xs - cx) ** 2 + (ys - cy) ** 2 <= radius**2] = color

    for ox, oy, orad in obstacles:
        disc(ox, oy, orad, OBSTACLE_COLOR)
    disc(target[0], target[1], target[2], TARGET_COLOR)
    for i, (x, y) in enumerate(pos):
        color = UAV_COLORS[i % len(UAV_COLORS)]
        disc(x, y, params.uav_radius, color)
        tip = np.array([x, y]) + 2 * params.uav_radius * np.array([math.cos(heading[i]), math.sin(heading[i])])
        for s in np.linspace(0.0, 1.0, 20):
            disc(x + s * (tip[0] - x), y + s * (tip[1] - y), 2, color)
    return frame
