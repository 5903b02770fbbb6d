"""The multi-UAV navigation world of the paper's §3.1-3.2 as a Gymnasium environment: its layouts, motion,
collisions, reward and observation, one step at a time (its constants are ``params``, its picture ``rendering``).

It stays one module past 350 lines: reset, step and the observation share the episode's state arrays in place."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from replication.contracts import RUNNING, TERMINAL
from replication.errors import ConfigError
from replication.world import rewards
from replication.world.params import EnvParams, RewardParams
from replication.world.rendering import draw_frame


class MultiUAVEnv(gym.Env):
    """Three UAVs fly to a target through random circular obstacles (the paper's §3.1-3.2).

    ## Description
    N UAVs (default 3, radius 10 px) fly in a W x H = 800 x 600 px world with M = 5 circular obstacles
    and one circular target, all placed at random on reset. A UAV moves at speed v in [5, 30] px/step
    along its heading psi. The team succeeds when a UAV reaches the target; it fails when any UAV hits
    an obstacle or another UAV, or when the step limit passes.

    ## Action space
    ``Box(-1, 1, shape=(N, 2), float32)``; row i is UAV i's [speed_change, turn_rate], scaled by
    ``max_speed_change`` (5 px/step) and ``max_turn_rate`` (pi/6 rad/step). Values outside [-1, 1] are
    clipped; a wrong shape or a non-finite value raises ``ValueError``.

    ## Dynamics
    v <- clip(v + 5 a_0, 5, 30); psi <- wrap(psi + pi/6 a_1); (x, y) <- (x, y) + v (cos psi, sin psi),
    then clipped so that the UAV's disc stays inside the world (the walls are not lethal, see boundary).

    ## Observation space
    ``Box(-1, 1, shape=(N, obs_dim), float32)``, obs_dim = 5 + 3 + 3 M + 4 (N - 1) (31 by default).
    Row i, relative to UAV i, normalised by W, H or the diagonal D, in blocks:
    own [x/W, y/H, (v - v_min)/(v_max - v_min), cos psi, sin psi]; target [dx/W, dy/H, d/D];
    obstacles [dx_1/W, dy_1/H, ..., dx_M/W, dy_M/H] then [gap_1/D, ..., gap_M/D] (gap = centre distance
    minus both radii); other UAVs j = i+1, i+2, ... (cyclic) [dx_j/W, dy_j/H, ...] then
    [cos psi_j, sin psi_j, ...]. The paper's state [x, y, v, psi] is the first block; the rest is what a UAV needs
    to see the target and the obstacles (an assumption, see paper/ASSUMPTIONS.md).

    ## Rewards
    One scalar team reward: the sum over UAVs and terms, divided by ``divisor`` (15). The terms
    (``replication.world.rewards``, each documented with its formula): alignment, speed, movement, progress,
    completion (+200 per UAV at the target), distance, task_completion, formation, collision (-150 per
    UAV that collides), boundary. ``info["reward_terms"]`` holds each term per UAV, before the divisor.

    ## Starting state
    Target anywhere with its disc inside the world; obstacles not overlapping the target or each other;
    UAVs at least ``target_start_distance`` from the target; every pair of bodies at least
    ``start_clearance`` px apart (edge to edge). v ~ U[v_min, v_max], psi ~ U[-pi, pi).
    ``reset(options={"layout": ...})`` starts from a given scene instead (the dict ``env.layout`` returns).

    ## Episode end
    Terminated: any UAV hits an obstacle (``collision_obstacle``) or another UAV (``collision_uav``), or,
    with ``lethal_walls``, touches a wall (``collision_wall``); or, with no collision, any UAV's centre is
    inside the target circle (``success``). A collision in the same step as reaching the target counts as a
    collision. Truncated: ``max_steps`` steps (``timeout``).

    ## Info
    ``reward_terms`` (term -> (N,) array), ``uav_state`` ((N, 4): x, y, v, psi), ``target`` ([x, y, r]),
    ``obstacles`` ((M, 3): x, y, r), ``outcome`` (one of running, success, collision_obstacle,
    collision_uav, collision_wall, timeout), ``coverage`` (share of ``coverage_cell``-sized grid cells visited
    so far), ``agent_rewards`` ((N,): each UAV's own terms summed and divided, r_i; they sum to the team
    reward), ``wall_contact`` ((N,) bool: the UAV's disc touches a wall after this step), ``collided`` ((N,) bool:
    the UAVs that collided this step).

    ## Assumption knobs
    ``obstacle_order`` ("placement": the obstacle blocks in placement order; "nearest": each UAV sees its
    obstacles sorted by edge gap), ``observation_frame`` ("world": offsets dx/W, dy/H and the others' absolute
    headings; "heading": offsets as (forward, left) / D in the UAV's own heading frame and the others' headings
    relative to its own), ``obstacle_gap_scale`` (0: obstacle gaps / D; s > 0: min(gap / s, 1), so the gaps
    that matter span the whole range), ``lethal_walls`` (see episode end), ``reward.motion_reward``
    ("commanded": the speed and movement terms use the speed v; "displacement": the distance actually
    moved this step, so a UAV pushed against a wall earns less for not moving).

    ## Departure knobs (training only: ``replication.spec.judged`` puts the paper's values back for every test)
    ``on_collision`` ("terminate", the paper's; "push_back": each UAV that collides takes the collision penalty
    and returns to where it was before the step, and the episode goes on to success or timeout) and
    ``reward.proximity_coef`` (c > 0 adds the potential-based term gamma Phi(s') - Phi(s) per UAV, Phi = -c sum
    max(0, 1 - gap / proximity_distance) over its obstacles and other UAVs, Phi = 0 at a terminal state,
    gamma = ``reward.shaping_gamma``).

    ## Arguments
    ``gym.make("replication/MultiUAV-v0", params=EnvParams(...), render_mode="rgb_array")``, or
    ``config=`` a config ``env`` mapping. ``render_mode="rgb_array"`` draws a frame in the style of Fig. 1.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(
        self,
        params: EnvParams | None = None,
        config: Mapping[str, Any] | None = None,
        render_mode: str | None = None,
    ):
        if params is not None and config is not None:
            raise ValueError("give either params or config, not both")
        self.params = EnvParams.from_config(config) if config is not None else (params or EnvParams())
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode: got {render_mode!r}, expected one of {self.metadata['render_modes']}")
        self.render_mode = render_mode
        p = self.params
        n = p.n_uavs
        self.action_space = spaces.Box(-1.0, 1.0, shape=(n, 2), dtype=np.float32)
        self.observation_space = spaces.Box(-1.0, 1.0, shape=(n, p.obs_dim), dtype=np.float32)
        self._diagonal = np.array(math.hypot(p.world_width, p.world_height))  # 0-d, see the constants below
        self._scale_rel = np.array([1.0 / p.world_width, 1.0 / p.world_height])
        self._action_scale = np.array([p.max_speed_change, p.max_turn_rate])
        self._set_step_constants()
        self._shaped = p.reward.proximity_coef != 0
        self.term_names = rewards.TERM_NAMES + ((rewards.SHAPING_TERM,) if self._shaped else ())
        self._term_row = {name: k for k, name in enumerate(self.term_names)}  # a term's row of the reward table
        self._potential = np.zeros(n)
        self._action_shape = self.action_space.shape
        speed_range = p.speed_max - p.speed_min
        self._own_scale = np.array([1.0 / p.world_width, 1.0 / p.world_height, 1.0 / speed_range])
        self._own_shift = np.array([0.0, 0.0, -p.speed_min / speed_range])
        m = p.n_obstacles
        # Bodies every UAV measures itself against, in one array: target, obstacles, then the UAVs.
        self._bodies = np.zeros((1 + m + n, 2))
        self._body_uavs = self._bodies[1 + m :]
        # Subtracted from centre distances to give edge gaps; -inf on a UAV's own column so it never hits itself.
        self._gap_offset = np.zeros((n, 1 + m + n))
        self._gap_offset[:, 1 : 1 + m] = p.obstacle_radius + p.uav_radius
        self._gap_offset[:, 1 + m :] = 2 * p.uav_radius
        self._gap_offset[:, 1 + m :][np.eye(n, dtype=bool)] = -np.inf
        # Columns of the other UAVs of each UAV, in cyclic order i+1, i+2, ...: (N, N-1).
        others = (np.arange(n)[:, None] + np.arange(1, n)[None, :]) % n
        self._other_rows = np.repeat(np.arange(n)[:, None], n - 1, axis=1)
        self._other_cols = others
        self._other_body_cols = 1 + m + others
        self._low = np.array([p.uav_radius, p.uav_radius])
        self._high = np.array([p.world_width - p.uav_radius, p.world_height - p.uav_radius])
        self._grid_shape = (
            math.ceil(p.world_height / p.coverage_cell),
            math.ceil(p.world_width / p.coverage_cell),
        )
        # UAV state [x, y, v, psi] per row; pos/speed/heading are views into it.
        self._state = np.zeros((n, 4))
        self._pos, self._speed, self._heading = self._state[:, :2], self._state[:, 2], self._state[:, 3]
        self._target = np.zeros(3)
        self._obstacles = np.zeros((m, 3))
        self._visited = np.zeros(self._grid_shape[0] * self._grid_shape[1], dtype=bool)  # row-major grid
        self._cell_stride = np.array([1, self._grid_shape[1]], dtype=np.intp)  # flat index = column + row * n_cols
        self._dist = np.zeros(n)
        self._steps = 0
        self._outcome = RUNNING

    def _set_step_constants(self) -> None:
        """The constants of step() as 0-d float64 arrays.

        numpy combines an array with a 0-d array faster than with a Python float, with the same bits; bench's
        env step is about 10% slower with plain floats and np.clip (60 vs 67 us), and config values read as
        Python ints would change bits in places. So they stay.
        """
        p = self.params
        self._k = RewardParams(
            **{
                f.name: np.array(float(value)) if isinstance(value, int | float) else value
                for f in dataclasses.fields(p.reward)
                for value in [getattr(p.reward, f.name)]
            }
        )
        self._speed_min, self._speed_max = np.array(float(p.speed_min)), np.array(float(p.speed_max))
        self._pi, self._two_pi = np.array(math.pi), np.array(2 * math.pi)
        self._target_radius, self._uav_diameter = np.array(float(p.target_radius)), np.array(2.0 * p.uav_radius)
        self._minus_one, self._one = np.array(-1.0), np.array(1.0)

    # ------------------------------------------------------------------ reset
    def _place(self, radius: float, keep_out: list[tuple[float, float, float]]) -> np.ndarray:
        """Rejection-sample a centre whose disc is inside the world and at least d from each (x, y, d)."""
        p = self.params
        for _ in range(10_000):
            xy = self.np_random.uniform((radius, radius), (p.world_width - radius, p.world_height - radius))
            if all(math.hypot(xy[0] - kx, xy[1] - ky) >= kd for kx, ky, kd in keep_out):
                return xy
        raise ConfigError("could not place all bodies: the world is too crowded for these radii and clearances")

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """A new episode on a random layout, or on ``options["layout"]`` (the dict ``layout`` returns: a test's or
        a user's hand-made scene; nothing is drawn then)."""
        super().reset(seed=seed)
        p = self.params
        given = (options or {}).get("layout")
        target, obstacles, uavs = self._random_layout() if given is None else self._checked_layout(given)
        self._target = np.array([target[0], target[1], p.target_radius])
        self._obstacles = np.column_stack([obstacles, np.full(p.n_obstacles, float(p.obstacle_radius))])
        self._state[:] = uavs
        self._bodies[0] = self._target[:2]
        self._bodies[1 : 1 + p.n_obstacles] = self._obstacles[:, :2]
        self._steps = 0
        self._outcome = RUNNING
        self._visited[:] = False
        self._mark_visited()
        delta, dist, gap = self._measure()
        self._dist = dist[:, 0]
        if self._shaped:
            self._potential = self._proximity_potential(gap)
        obs = self._observation(delta, gap, np.cos(self._heading), np.sin(self._heading))
        return obs, self._info(np.zeros((len(self.term_names), p.n_uavs)))

    def _random_layout(self) -> tuple[tuple[float, float], np.ndarray, np.ndarray]:
        """Target, obstacle centres (M, 2) and UAV states (N, 4: x, y, speed, heading) drawn from ``np_random``,
        each body clear of the ones placed before it."""
        p = self.params
        gap = p.start_clearance
        tx, ty = self._place(p.target_radius, [])
        obstacles = []
        for _ in range(p.n_obstacles):
            keep_out = [(tx, ty, p.target_radius + p.obstacle_radius + gap)]
            keep_out += [(ox, oy, 2 * p.obstacle_radius + gap) for ox, oy in obstacles]
            obstacles.append(tuple(self._place(p.obstacle_radius, keep_out)))
        uavs = []
        for _ in range(p.n_uavs):
            keep_out = [(tx, ty, max(p.target_start_distance, p.target_radius + p.uav_radius + gap))]
            keep_out += [(ox, oy, p.obstacle_radius + p.uav_radius + gap) for ox, oy in obstacles]
            keep_out += [(ux, uy, 2 * p.uav_radius + gap) for ux, uy in uavs]
            uavs.append(tuple(self._place(p.uav_radius, keep_out)))
        speed = self.np_random.uniform(p.speed_min, p.speed_max, size=p.n_uavs)
        heading = self.np_random.uniform(-math.pi, math.pi, size=p.n_uavs)
        state = np.column_stack([np.array(uavs, dtype=float).reshape(p.n_uavs, 2), speed, heading])
        return (tx, ty), np.array(obstacles, dtype=float).reshape(p.n_obstacles, 2), state

    def _checked_layout(self, layout: Mapping) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """A given layout's arrays, or ValueError naming the key, what it got and the shape expected."""
        p = self.params
        expected = {"target": (2,), "obstacles": (p.n_obstacles, 2), "uavs": (p.n_uavs, 4)}
        arrays = {}
        for key, shape in expected.items():
            if key not in layout:
                raise ValueError(f"layout: no {key!r}, expected keys {', '.join(expected)} (see MultiUAVEnv.layout)")
            a = np.asarray(layout[key], dtype=float)
            if a.shape != shape or not np.isfinite(a).all():
                raise ValueError(f"layout.{key}: got {a.tolist()}, expected finite values of shape {shape}")
            arrays[key] = a
        return arrays["target"], arrays["obstacles"], arrays["uavs"]

    @property
    def layout(self) -> dict[str, np.ndarray]:
        """The episode's scene as copies: ``target`` (x, y), ``obstacles`` (M, 2) centres, ``uavs`` (N, 4) rows of
        x, y, speed, heading (radians); radii are the params'. ``reset(options={"layout": ...})`` takes it back."""
        return {
            "target": self._target[:2].copy(),
            "obstacles": self._obstacles[:, :2].copy(),
            "uavs": self._state.copy(),
        }

    # ------------------------------------------------------------------ step
    def _check_action(self, action) -> np.ndarray:
        a = np.asarray(action, dtype=np.float64)
        expected = self._action_shape
        if a.shape != expected:
            raise ValueError(f"action: got shape {a.shape}, expected {expected} ([speed_change, turn_rate] per UAV)")
        if not math.isfinite(a.sum()) and not np.isfinite(a).all():  # the sum is the fast check; it can overflow
            raise ValueError(f"action: got non-finite values {a.tolist()}, expected finite values in [-1, 1]")
        return np.minimum(np.maximum(a, self._minus_one), self._one) * self._action_scale  # px/step, rad/step

    def step(self, action):
        if self._outcome != RUNNING:
            raise RuntimeError(f"step() called after the episode ended ({self._outcome}); call reset()")
        a = self._check_action(action)
        p, r = self.params, self._k
        m = p.n_obstacles
        speed, heading, pos = self._speed, self._heading, self._pos
        push_back = p.on_collision == "push_back"
        start = pos.copy() if r.motion_reward == "displacement" else None
        before = pos.copy() if push_back else None  # where a UAV that collides returns to
        np.minimum(np.maximum(speed + a[:, 0], self._speed_min), self._speed_max, out=speed)
        np.mod(heading + a[:, 1] + self._pi, self._two_pi, out=heading)
        heading -= self._pi
        cos_h, sin_h = np.cos(heading), np.sin(heading)
        pos[:, 0] += speed * cos_h
        pos[:, 1] += speed * sin_h
        np.minimum(np.maximum(pos, self._low, out=pos), self._high, out=pos)
        self._steps += 1
        self._mark_visited()

        delta, dist, gap = self._measure()
        if push_back:
            collided, (delta, dist, gap) = self._push_back(before, self._hits(gap), (delta, dist, gap))
            no_hit = np.zeros(p.n_uavs, dtype=bool)
            hits = (no_hit, no_hit, no_hit)
        else:
            hits = self._hits(gap)
        prev_dist, target_dist = self._dist, dist[:, 0]
        self._dist = target_dist
        nearest_uav_gap = gap[:, 1 + m :].min(axis=1)
        wall_gap = np.minimum(pos - self._low, self._high - pos).min(axis=1)
        reached = target_dist < self._target_radius
        ended_by = self._end_episode(*hits, reached)
        if not push_back:
            collided = ended_by
        nearest_uav = nearest_uav_gap + self._uav_diameter  # centre distance; inf for a lone UAV
        moved = speed if start is None else np.hypot(*(pos - start).T)  # px this step

        terms = np.empty((len(self.term_names), p.n_uavs))  # one row per term, filled by name
        row = self._term_row
        terms[row["alignment"]] = rewards.alignment_reward(cos_h, sin_h, delta[:, 0], target_dist, r.alignment_coef)
        terms[row["speed"]] = rewards.speed_reward(moved, r.v_opt, self._speed_max, r.speed_coef)
        terms[row["movement"]] = rewards.movement_reward(moved, self._speed_max, r.movement_coef)
        terms[row["progress"]] = rewards.progress_reward(prev_dist, target_dist, self._speed_max, r.progress_coef)
        terms[row["completion"]] = rewards.completion_reward(reached, r.completion_bonus)
        terms[row["distance"]] = rewards.distance_penalty(target_dist, self._diagonal, r.distance_coef)
        success = self._outcome == "success"
        terms[row["task_completion"]] = rewards.task_completion_reward(success, r.task_completion_bonus)
        terms[row["formation"]] = rewards.formation_reward(nearest_uav, r.formation_distance, r.formation_coef)
        terms[row["collision"]] = rewards.collision_penalty(collided, r.collision_penalty)
        terms[row["boundary"]] = rewards.boundary_penalty(wall_gap, r.boundary_coef, r.boundary_decay)
        terminated = self._outcome in TERMINAL
        if self._shaped:  # a terminal state's potential is 0, so the shaped optimum is the paper reward's
            potential = np.zeros(p.n_uavs) if terminated else self._proximity_potential(gap)
            terms[row[rewards.SHAPING_TERM]] = rewards.shaping_reward(potential, self._potential, r.shaping_gamma)
            self._potential = potential
        reward = float(terms.sum()) / p.reward.divisor
        truncated = self._outcome == "timeout"
        obs = self._observation(delta, gap, cos_h, sin_h)
        return obs, reward, terminated, truncated, self._info(terms, wall_gap <= 0, collided)

    def _hits(self, gap: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Which UAVs hit an obstacle, another UAV, or (with ``lethal_walls``) a wall, from the edge gaps."""
        p, m = self.params, self.params.n_obstacles
        hit_obstacle = gap[:, 1 : 1 + m].min(axis=1) < 0 if m else np.zeros(p.n_uavs, dtype=bool)
        hit_uav = gap[:, 1 + m :].min(axis=1) < 0
        if p.lethal_walls:
            hit_wall = np.minimum(self._pos - self._low, self._high - self._pos).min(axis=1) <= 0
        else:
            hit_wall = np.zeros(p.n_uavs, dtype=bool)
        return hit_obstacle, hit_uav, hit_wall

    def _push_back(self, start: np.ndarray, hits, measured: tuple) -> tuple[np.ndarray, tuple]:
        """Crash-tolerant step (``on_collision: push_back``): every UAV that collided returns to where it was.

        Returning one UAV can put it in another's new path, so this repeats until no UAV collides; the positions
        before the step were collision-free, so it ends within N rounds. Returns which UAVs collided (each takes
        the collision penalty once) and the measurements of the final positions. A returned UAV keeps its new speed
        and heading, and the grid cell it reached before it was pushed back counts as visited. ``measured`` is the
        step's ``_measure()``, returned as it is when nobody collided.
        """
        collided = np.zeros(self.params.n_uavs, dtype=bool)
        hit = hits[0] | hits[1] | hits[2]
        while np.count_nonzero(hit & ~collided):
            collided |= hit
            self._pos[collided] = start[collided]
            measured = self._measure()
            hit_obstacle, hit_uav, hit_wall = self._hits(measured[2])
            hit = hit_obstacle | hit_uav | hit_wall
        return collided, measured

    def _proximity_potential(self, gap: np.ndarray) -> np.ndarray:
        """Phi_i over UAV i's obstacles and other UAVs (its own column is +inf: it counts for nothing)."""
        r = self._k
        return rewards.proximity_potential(gap[:, 1:], r.proximity_coef, r.proximity_distance)

    def _end_episode(self, hit_obstacle, hit_uav, hit_wall, reached) -> np.ndarray:
        """Set the outcome (a collision beats reaching the target); return which UAVs collided."""
        if np.count_nonzero(hit_obstacle):
            self._outcome = "collision_obstacle"
        elif np.count_nonzero(hit_uav):
            self._outcome = "collision_uav"
        elif np.count_nonzero(hit_wall):
            self._outcome = "collision_wall"
        elif np.count_nonzero(reached):
            self._outcome = "success"
        elif self._steps >= self.params.max_steps:
            self._outcome = "timeout"
        return hit_obstacle | hit_uav | hit_wall

    # ------------------------------------------------------------------ geometry
    def _measure(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Offsets (N, B, 2), centre distances (N, B) and edge gaps (N, B) from each UAV to every body.

        Bodies are [target, obstacles..., UAVs...]; a UAV's gap to itself is +inf.
        """
        self._body_uavs[:] = self._pos
        delta = self._bodies[None, :, :] - self._pos[:, None, :]
        dist = np.hypot(delta[..., 0], delta[..., 1])
        return delta, dist, dist - self._gap_offset

    def _mark_visited(self) -> None:
        cells = (self._pos * (1.0 / self.params.coverage_cell)).astype(np.intp)  # (column, row) per UAV
        self._visited[cells @ self._cell_stride] = True

    def _observation(self, delta: np.ndarray, gap: np.ndarray, cos_h: np.ndarray, sin_h: np.ndarray) -> np.ndarray:
        """The (N, obs_dim) float32 observation from the offsets and gaps of ``_measure`` (see the class doc)."""
        p = self.params
        n, m = p.n_uavs, p.n_obstacles
        own = np.empty((n, 5))
        own[:, :3] = self._state[:, :3] * self._own_scale + self._own_shift
        own[:, 3] = cos_h
        own[:, 4] = sin_h
        rel = self._offsets(delta, cos_h, sin_h)  # (N, B, 2) per body
        scaled_gap = gap * (1.0 / self._diagonal)  # target column: centre distance (its offset is 0)
        if p.obstacle_gap_scale > 0 and m:
            scaled_gap[:, 1 : 1 + m] = np.minimum(gap[:, 1 : 1 + m] * (1.0 / p.obstacle_gap_scale), 1.0)
        if p.obstacle_order == "nearest" and m:  # each UAV's obstacles sorted by its own edge gap
            order = 1 + np.argsort(gap[:, 1 : 1 + m], axis=1, kind="stable")
            rows = np.arange(n)[:, None]
            rel, scaled_gap = rel.copy(), scaled_gap.copy()
            rel[:, 1 : 1 + m], scaled_gap[:, 1 : 1 + m] = rel[rows, order], scaled_gap[rows, order]
        parts = (
            own,
            rel[:, 0],
            scaled_gap[:, :1],
            rel[:, 1 : 1 + m].reshape(n, -1),
            scaled_gap[:, 1 : 1 + m],
            rel[self._other_rows, self._other_body_cols].reshape(n, -1),
            self._other_headings(own, cos_h, sin_h).reshape(n, -1),
        )
        return np.concatenate(parts, axis=1, dtype=np.float32)

    def _offsets(self, delta: np.ndarray, cos_h: np.ndarray, sin_h: np.ndarray) -> np.ndarray:
        """Offsets to every body: dx/W, dy/H (world frame) or forward/left over D (each UAV's heading frame)."""
        if self.params.observation_frame == "world":
            return delta * self._scale_rel
        c, s = cos_h[:, None], sin_h[:, None]
        dx, dy = delta[..., 0] * (1.0 / self._diagonal), delta[..., 1] * (1.0 / self._diagonal)
        return np.stack((c * dx + s * dy, c * dy - s * dx), axis=-1)

    def _other_headings(self, own: np.ndarray, cos_h: np.ndarray, sin_h: np.ndarray) -> np.ndarray:
        """(N, N-1, 2) cos, sin of each other UAV's heading: absolute, or relative to UAV i's in the heading frame."""
        theirs = own[self._other_cols, 3:5]
        if self.params.observation_frame == "world":
            return theirs
        c, s = cos_h[:, None], sin_h[:, None]
        return np.stack((c * theirs[..., 0] + s * theirs[..., 1], c * theirs[..., 1] - s * theirs[..., 0]), axis=-1)

    def _info(
        self, terms: np.ndarray, at_wall: np.ndarray | None = None, collided: np.ndarray | None = None
    ) -> dict[str, Any]:
        n = self.params.n_uavs
        return {
            "reward_terms": dict(zip(self.term_names, terms)),  # noqa: B905 (lengths equal by construction)
            "collided": np.zeros(n, dtype=bool) if collided is None else collided,  # UAVs that collided this step
            "agent_rewards": terms.sum(axis=0) / self.params.reward.divisor,  # r_i: UAV i's terms, divided
            "wall_contact": np.zeros(n, dtype=bool) if at_wall is None else at_wall,  # disc touching a wall
            "uav_state": self._state.copy(),
            "target": self._target.copy(),
            "obstacles": self._obstacles.copy(),
            "outcome": self._outcome,
            "coverage": float(np.count_nonzero(self._visited)) / self._visited.size,
        }

    # ------------------------------------------------------------------ render
    def render(self):
        if self.render_mode != "rgb_array":
            return None
        return draw_frame(self.params, self._pos, self._heading, self._target, self._obstacles)
