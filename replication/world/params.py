"""The world's constants (config ``env``, its ``reward`` table): what the env, the controllers and the checks
build from a config; the defaults are config.yaml's (a test keeps them equal)."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any


@dataclasses.dataclass(frozen=True)
class RewardParams:
    """Reward constants; the defaults are config.yaml's (a test keeps them equal)."""

    divisor: float = 15.0
    alignment_coef: float = 3.0
    speed_coef: float = 2.0
    v_opt: float = 20.0
    movement_coef: float = 1.5
    progress_coef: float = 10.0
    distance_coef: float = 1.0
    completion_bonus: float = 200.0
    task_completion_bonus: float = 50.0
    formation_coef: float = 0.5
    formation_distance: float = 100.0
    collision_penalty: float = 150.0
    boundary_coef: float = 2.0
    boundary_decay: float = 20.0
    motion_reward: str = "commanded"  # speed and movement terms on the "commanded" speed or the actual "displacement"
    proximity_coef: float = 0.0  # departure: potential-based proximity shaping c (the paper's reward has none)
    proximity_distance: float = 60.0  # assumed with it: d_0, the gap (px) below which the potential falls
    shaping_gamma: float = 0.98  # the discount of the shaping term F = gamma Phi(s') - Phi(s): sac.gamma


@dataclasses.dataclass(frozen=True)
class EnvParams:
    """World constants; the defaults are config.yaml's ``env`` section (a test keeps them equal)."""

    world_width: float = 800.0
    world_height: float = 600.0
    n_uavs: int = 3
    uav_radius: float = 10.0
    speed_min: float = 5.0
    speed_max: float = 30.0
    max_speed_change: float = 5.0
    max_turn_rate: float = math.pi / 6
    n_obstacles: int = 5
    obstacle_radius: float = 20.0
    target_radius: float = 40.0
    max_steps: int = 300
    start_clearance: float = 30.0
    target_start_distance: float = 250.0
    coverage_cell: float = 40.0
    obstacle_order: str = "placement"  # obstacles in the observation: "placement" order or "nearest" first
    observation_frame: str = "world"  # offsets as world (dx/W, dy/H) or "heading" (forward/left over D)
    obstacle_gap_scale: float = 0.0  # 0: obstacle gaps over D; > 0: gap / this many px, capped at 1
    lethal_walls: bool = False  # a UAV touching a wall ends the episode as a collision (collision_wall)
    on_collision: str = "terminate"  # the paper's: a collision ends the episode; departure: "push_back"
    reward: RewardParams = RewardParams()

    @classmethod
    def from_config(cls, env_cfg: Mapping[str, Any]) -> EnvParams:
        """Build from a config ``env`` mapping (already schema-validated)."""
        values = dict(env_cfg)
        reward = RewardParams(**values.pop("reward", {}))
        return cls(reward=reward, **values)

    @property
    def obs_dim(self) -> int:
        """Own state (5) + target (3) + each obstacle (3) + each other UAV (4)."""
        return 5 + 3 + 3 * self.n_obstacles + 4 * (self.n_uavs - 1)
