"""The reward terms of §3.2, one pure function each, vectorised over the N UAVs.

Each function returns an array of shape (N,): that term's contribution for every UAV before the
team total is divided by ``divisor``. Names follow the paper's term names. Positions in px, speeds
in px/step, angles in rad.
"""

from __future__ import annotations

import numpy as np

_ZERO = np.array(0.0)  # 0-d: numpy is faster with 0-d arrays than with Python floats, and the bits are the same


def alignment_reward(
    cos_heading: np.ndarray, sin_heading: np.ndarray, to_target: np.ndarray, dist: np.ndarray, coef: float
) -> np.ndarray:
    """coef * max(0, cos phi)^2, phi = angle between the heading and the direction to the target (§3.2)."""
    cos_phi = (cos_heading * to_target[:, 0] + sin_heading * to_target[:, 1]) / np.maximum(dist, 1e-9)
    return coef * np.maximum(cos_phi, _ZERO) ** 2


def speed_reward(speed: np.ndarray, v_opt: float, v_max: float, coef: float) -> np.ndarray:
    """coef * exp(-0.5 * ((v - v_opt) / (v_max / 4))^2): prefer cruising near v_opt (§3.2)."""
    return coef * np.exp(-0.5 * ((speed - v_opt) / (v_max / 4.0)) ** 2)


def movement_reward(speed: np.ndarray, v_max: float, coef: float) -> np.ndarray:
    """coef * v / v_max: reward for moving at all (§4.1 "movement reward 1.5"; form assumed)."""
    return coef * speed / v_max


def progress_reward(prev_dist: np.ndarray, dist: np.ndarray, v_max: float, coef: float) -> np.ndarray:
    """coef * (d_prev - d) / v_max: distance closed on the target this step, in units of v_max (assumed)."""
    return coef * (prev_dist - dist) / v_max


def completion_reward(reached: np.ndarray, bonus: float) -> np.ndarray:
    """bonus for each UAV that is inside the target circle (§3.2: +200 per UAV)."""
    return bonus * reached


def distance_penalty(dist: np.ndarray, diagonal: float, coef: float) -> np.ndarray:
    """-coef * d / diagonal: standing penalty for being far from the target (assumed)."""
    return -coef * dist / diagonal


def task_completion_reward(success: bool, bonus: float) -> float:
    """bonus to every UAV (the same for all) when the mission succeeds (the paper's global bonus; size assumed)."""
    return bonus if success else 0.0


def formation_reward(nearest_dist: np.ndarray, preferred: float, coef: float) -> np.ndarray:
    """coef * exp(-((d_nn - preferred) / preferred)^2): keep the nearest other UAV near ``preferred`` px (assumed)."""
    return coef * np.exp(-(((nearest_dist - preferred) / preferred) ** 2))


def collision_penalty(collided: np.ndarray, penalty: float) -> np.ndarray:
    """-penalty for each UAV that hit an obstacle or another UAV (§3.2: -150 per UAV)."""
    return -penalty * collided


def boundary_penalty(wall_gap: np.ndarray, coef: float, decay: float) -> np.ndarray:
    """-coef * exp(-gap / decay), gap = free distance to the nearest wall: smooth exponential decay (§3.2)."""
    return -coef * np.exp(-np.maximum(wall_gap, _ZERO) / decay)


TERM_NAMES = (
    "alignment",
    "speed",
    "movement",
    "progress",
    "completion",
    "distance",
    "task_completion",
    "formation",
    "collision",
    "boundary",
)

SHAPING_TERM = "proximity"  # appended to TERM_NAMES only where env.reward.proximity_coef is set (a departure)


def proximity_potential(gaps: np.ndarray, coef: float, distance: float) -> np.ndarray:
    """Phi_i = -coef * sum_j max(0, 1 - gap_ij / distance) over the obstacles and other UAVs j of each UAV i.

    ``gaps`` (N, bodies) are edge gaps in px (+inf where a body is not counted); the shaping term built from it,
    gamma Phi(s') - Phi(s), is potential-based (Ng, Harada & Russell 1999), so it keeps the optimal policy.
    """
    return -coef * np.maximum(1.0 - gaps * (1.0 / distance), _ZERO).sum(axis=1)


def shaping_reward(potential: np.ndarray, prev_potential: np.ndarray, gamma: float) -> np.ndarray:
    """F_i = gamma * Phi_i(s') - Phi_i(s), per UAV: the potential-based proximity shaping term."""
    return gamma * potential - prev_potential
