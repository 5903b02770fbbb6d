"""The multi-UAV env: API conformance, seeding, reward formulas, termination cases, action mapping, rendering."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import yaml
from gymnasium.utils.env_checker import check_env

import replication
from replication.contracts import OUTCOMES, RUNNING
from replication.world import rewards
from replication.world.env import MultiUAVEnv
from replication.world.params import EnvParams, RewardParams
from replication.world.rendering import TARGET_COLOR, UAV_COLORS

ROOT = Path(__file__).resolve().parent.parent
SLOW = np.array([-1.0, 0.0])  # speed change -5 (floored at 5 px/step), no turn


# ---------------------------------------------------------------------- helpers
def fresh(seed: int = 0, **params) -> MultiUAVEnv:
    env = MultiUAVEnv(params=EnvParams(**params))
    env.reset(seed=seed)
    return env


def put(env: MultiUAVEnv, i: int, xy, speed: float, heading: float):
    """Place UAV i by hand: the episode restarts on its layout with UAV i moved; returns what reset returns."""
    layout = env.layout
    layout["uavs"][i] = [*xy, speed, heading]
    return env.reset(options={"layout": layout})


def pos(env: MultiUAVEnv, i: int) -> np.ndarray:
    return env.layout["uavs"][i, :2]


def safe_spots(env: MultiUAVEnv, count: int, avoid=(), margin: float = 60.0) -> list[np.ndarray]:
    """Grid points at least ``margin`` px (edge to edge) from every obstacle, the target, the walls and each other."""
    p, layout = env.params, env.layout
    chosen: list[np.ndarray] = [np.asarray(a, dtype=float) for a in avoid]
    out = []
    for y in np.arange(80.0, p.world_height - 79.0, 20.0):
        for x in np.arange(80.0, p.world_width - 79.0, 20.0):
            xy = np.array([x, y])
            if np.hypot(*(xy - layout["target"])) < p.target_radius + p.uav_radius + margin:
                continue
            if any(np.hypot(*(xy - o)) < p.obstacle_radius + p.uav_radius + margin for o in layout["obstacles"]):
                continue
            if any(np.hypot(*(xy - c)) < 2 * p.uav_radius + margin for c in chosen):
                continue
            chosen.append(xy)
            out.append(xy)
            if len(out) == count:
                return out
    raise AssertionError("no safe spots found")


def park(env: MultiUAVEnv, indices, avoid=()) -> None:
    """Put the given UAVs at safe spots, slow (5 px/step): with action SLOW they stay harmless for a few steps."""
    for i, xy in zip(indices, safe_spots(env, len(indices), avoid), strict=True):
        put(env, i, xy, env.params.speed_min, 0.0)


def toward_centre(env: MultiUAVEnv, xy) -> np.ndarray:
    centre = np.array([env.params.world_width / 2, env.params.world_height / 2])
    d = centre - np.asarray(xy)
    return d / np.hypot(*d)


def approach(env: MultiUAVEnv, i: int, body, start_dist: float) -> None:
    """Put UAV i ``start_dist`` px from ``body``'s centre, on the world-centre side, heading at it at 5 px/step."""
    u = toward_centre(env, body[:2])
    xy = body[:2] + start_dist * u
    put(env, i, xy, env.params.speed_min, math.atan2(-u[1], -u[0]))


def same_info(a: dict, b: dict) -> bool:
    if a.keys() != b.keys():
        return False
    for k in a:
        x, y = a[k], b[k]
        if isinstance(x, dict):
            if not same_info(x, y):
                return False
        elif isinstance(x, np.ndarray):
            if not np.array_equal(x, y):
                return False
        elif x != y:
            return False
    return True


# ---------------------------------------------------------------------- API
def test_check_env_passes_on_registered_env():
    env = gym.make(replication.ENV_ID)
    check_env(env.unwrapped)
    assert env.unwrapped.observation_space.shape == (3, 31)
    assert env.unwrapped.action_space.shape == (3, 2)


OPTIONAL_ENV_KEYS = {"observation_frame": "world", "obstacle_gap_scale": 0.0, "on_collision": "terminate"}
OPTIONAL_REWARD_KEYS = {"proximity_coef": 0.0, "proximity_distance": 60.0, "shaping_gamma": 0.98}  # not in config.yaml


def _same(default, configured) -> bool:
    if isinstance(default, str | bool):
        return default == configured
    return math.isclose(default, configured)


def test_defaults_equal_config_yaml_env_section():
    env_cfg = yaml.safe_load((ROOT / "config.yaml").read_text())["env"]
    defaults = EnvParams()
    fields = {f.name for f in dataclasses.fields(EnvParams)} - {"reward"}
    assert fields == set(env_cfg) - {"reward"} | set(OPTIONAL_ENV_KEYS)
    for name in fields:
        assert _same(getattr(defaults, name), env_cfg.get(name, OPTIONAL_ENV_KEYS.get(name))), name
    reward_fields = {f.name for f in dataclasses.fields(RewardParams)}
    assert reward_fields == set(env_cfg["reward"]) | set(OPTIONAL_REWARD_KEYS)
    for name in reward_fields:
        assert _same(getattr(defaults.reward, name), env_cfg["reward"].get(name, OPTIONAL_REWARD_KEYS.get(name))), name
    assert EnvParams.from_config(env_cfg) == defaults


def test_seeded_determinism():
    actions = np.random.default_rng(123).uniform(-1, 1, size=(60, 3, 2)).astype(np.float32)

    def trajectory(seed):
        env = MultiUAVEnv()
        obs, info = env.reset(seed=seed)
        out = [(obs, 0.0, info)]
        for a in actions:
            obs, reward, terminated, truncated, info = env.step(a)
            out.append((obs, reward, info))
            if terminated or truncated:
                break
        return out

    a, b, c = trajectory(7), trajectory(7), trajectory(8)
    assert len(a) == len(b)
    for (oa, ra, ia), (ob, rb, ib) in zip(a, b, strict=True):
        assert np.array_equal(oa, ob)
        assert ra == rb
        assert same_info(ia, ib)
    assert not np.array_equal(a[0][0], c[0][0])
    assert not np.array_equal(a[0][2]["target"], c[0][2]["target"])


def test_observation_stays_in_space_over_random_rollouts():
    env = MultiUAVEnv()
    rng = np.random.default_rng(0)
    for seed in range(20):
        obs, _ = env.reset(seed=seed)
        assert obs.dtype == np.float32 and env.observation_space.contains(obs)
        while True:
            obs, reward, terminated, truncated, _ = env.step(rng.uniform(-1, 1, (3, 2)))
            assert env.observation_space.contains(obs), seed
            assert isinstance(reward, float) and math.isfinite(reward)
            if terminated or truncated:
                break


def test_observation_layout_first_block():
    env = fresh(3)
    obs, _ = put(env, 0, (200.0, 150.0), 17.5, 0.0)
    # own block: x/W, y/H, (v - v_min)/(v_max - v_min), cos psi, sin psi
    np.testing.assert_allclose(obs[0, :5], [0.25, 0.25, 0.5, 1.0, 0.0], atol=1e-7)
    dx, dy = env.layout["target"] - (200.0, 150.0)
    np.testing.assert_allclose(obs[0, 5:8], [dx / 800, dy / 600, math.hypot(dx, dy) / 1000], rtol=1e-6)


def test_info_keys_and_shapes():
    env = MultiUAVEnv()
    _, info = env.reset(seed=1)
    for step_info in (info, env.step(np.zeros((3, 2), np.float32))[4]):
        keys = {"reward_terms", "uav_state", "target", "obstacles", "outcome", "coverage", "agent_rewards"}
        assert set(step_info) == keys | {"wall_contact", "collided"}
        assert step_info["agent_rewards"].shape == (3,) and step_info["wall_contact"].dtype == bool
        assert tuple(step_info["reward_terms"]) == rewards.TERM_NAMES
        assert all(v.shape == (3,) for v in step_info["reward_terms"].values())
        assert step_info["uav_state"].shape == (3, 4)
        assert step_info["target"].shape == (3,) and step_info["target"][2] == 40
        assert step_info["obstacles"].shape == (5, 3) and np.all(step_info["obstacles"][:, 2] == 20)
        assert step_info["outcome"] in (RUNNING, *OUTCOMES)
        assert 0.0 < step_info["coverage"] <= 1.0
    assert all(np.all(v == 0) for v in info["reward_terms"].values())  # reset: no reward yet


def test_render_rgb_array_frame():
    env = MultiUAVEnv(render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (600, 800, 3) and frame.dtype == np.uint8
    for color in (*UAV_COLORS[:3], TARGET_COLOR):  # red, yellow, blue UAVs and the green target
        assert np.all(frame == color, axis=-1).any(), color
    assert MultiUAVEnv().render() is None
    with pytest.raises(ValueError):
        MultiUAVEnv(render_mode="human")


# ---------------------------------------------------------------------- reward terms
def test_alignment_reward():
    to_target = np.array([[3.0, 4.0]] * 4)
    dist = np.array([5.0, 5.0, 5.0, 5.0])
    heading = np.array([0.0, math.pi / 2, math.pi, math.atan2(4, 3)])
    # cos phi = 0.6, 0.8, -0.6, 1 -> 3 * 0.36, 3 * 0.64, 0, 3
    aligned = rewards.alignment_reward(np.cos(heading), np.sin(heading), to_target, dist, 3.0)
    np.testing.assert_allclose(aligned, [1.08, 1.92, 0.0, 3.0])
    assert rewards.alignment_reward(np.ones(1), np.zeros(1), np.zeros((1, 2)), np.zeros(1), 3.0)[0] == 0.0  # at target


def test_speed_reward():
    # 2 * exp(-0.5 ((v - 20) / 7.5)^2): v = 20 -> 2; 27.5 -> 2 e^-0.5; 5 -> 2 e^-2
    got = rewards.speed_reward(np.array([20.0, 27.5, 12.5, 5.0]), 20.0, 30.0, 2.0)
    np.testing.assert_allclose(got, [2.0, 1.2130613194252668, 1.2130613194252668, 0.2706705664732254])


def test_movement_reward():
    np.testing.assert_allclose(rewards.movement_reward(np.array([30.0, 15.0, 5.0]), 30.0, 1.5), [1.5, 0.75, 0.25])


def test_progress_reward():
    got = rewards.progress_reward(np.array([100.0, 100.0, 50.0]), np.array([85.0, 106.0, 50.0]), 30.0, 10.0)
    np.testing.assert_allclose(got, [5.0, -2.0, 0.0])  # 10 * (d_prev - d) / 30


def test_completion_reward():
    np.testing.assert_array_equal(rewards.completion_reward(np.array([True, False, True]), 200.0), [200, 0, 200])


def test_distance_penalty():
    # the 800 x 600 world's diagonal is 1000 px
    np.testing.assert_allclose(rewards.distance_penalty(np.array([500.0, 250.0, 0.0]), 1000.0, 1.0), [-0.5, -0.25, 0])


def test_task_completion_reward():
    assert rewards.task_completion_reward(True, 50.0) == 50.0
    assert rewards.task_completion_reward(False, 50.0) == 0.0


def test_formation_reward():
    # 0.5 * exp(-((d - 100) / 100)^2): d = 100 -> 0.5; 150 or 50 -> 0.5 e^-0.25; alone (inf) -> 0
    got = rewards.formation_reward(np.array([100.0, 150.0, 50.0, np.inf]), 100.0, 0.5)
    np.testing.assert_allclose(got, [0.5, 0.38940039153570244, 0.38940039153570244, 0.0])


def test_collision_penalty():
    np.testing.assert_array_equal(rewards.collision_penalty(np.array([True, False, True]), 150.0), [-150, 0, -150])


def test_boundary_penalty():
    # -2 exp(-gap / 20), gap clipped at 0: gap 0 -> -2; 20 -> -2 e^-1; 200 -> -2 e^-10
    got = rewards.boundary_penalty(np.array([0.0, 20.0, 200.0, -5.0]), 2.0, 20.0)
    np.testing.assert_allclose(got, [-2.0, -0.7357588823428847, -9.079985952496971e-05, -2.0])


def test_step_reward_is_sum_of_terms_over_divisor_and_terms_match_formulas():
    env = MultiUAVEnv()
    rng = np.random.default_rng(5)
    _, info = env.reset(seed=11)
    prev_dist = np.hypot(*(info["target"][:2] - info["uav_state"][:, :2]).T)
    for _ in range(10):
        _, reward, terminated, truncated, info = env.step(rng.uniform(-1, 1, (3, 2)))
        terms = info["reward_terms"]
        assert math.isclose(reward, sum(float(t.sum()) for t in terms.values()) / 15.0, rel_tol=1e-12)
        x, y, v, psi = info["uav_state"].T
        d = info["target"][:2] - info["uav_state"][:, :2]
        dist = np.hypot(d[:, 0], d[:, 1])
        cos_phi = (np.cos(psi) * d[:, 0] + np.sin(psi) * d[:, 1]) / dist
        np.testing.assert_allclose(terms["alignment"], 3 * np.maximum(cos_phi, 0) ** 2)
        np.testing.assert_allclose(terms["speed"], 2 * np.exp(-0.5 * ((v - 20) / 7.5) ** 2))
        np.testing.assert_allclose(terms["movement"], 1.5 * v / 30)
        np.testing.assert_allclose(terms["progress"], 10 * (prev_dist - dist) / 30)
        np.testing.assert_allclose(terms["distance"], -dist / 1000)
        wall = np.minimum.reduce([x - 10, 790 - x, y - 10, 590 - y])
        np.testing.assert_allclose(terms["boundary"], -2 * np.exp(-wall / 20))
        pair = np.hypot(*(info["uav_state"][:, None, :2] - info["uav_state"][None, :, :2]).transpose(2, 0, 1))
        nearest = np.where(np.eye(3, dtype=bool), np.inf, pair).min(axis=1)
        np.testing.assert_allclose(terms["formation"], 0.5 * np.exp(-(((nearest - 100) / 100) ** 2)))
        prev_dist = dist
        if terminated or truncated:
            break


# ---------------------------------------------------------------------- episode ends
def test_obstacle_hit_terminates_with_collision_obstacle():
    env = fresh(0)
    obstacle = env.layout["obstacles"][2]
    approach(env, 0, obstacle, 31.0)  # 31 -> 26 px from the centre after one step: overlap (20 + 10 = 30)
    park(env, [1, 2], avoid=[pos(env, 0)])
    _, reward, terminated, truncated, info = env.step(np.array([SLOW] * 3))
    assert terminated and not truncated
    assert info["outcome"] == "collision_obstacle"
    np.testing.assert_array_equal(info["reward_terms"]["collision"], [-150.0, 0.0, 0.0])
    assert info["reward_terms"]["task_completion"].sum() == 0
    with pytest.raises(RuntimeError):
        env.step(np.zeros((3, 2)))


def test_near_miss_of_obstacle_is_not_a_collision():
    env = fresh(0)
    approach(env, 0, env.layout["obstacles"][2], 36.0)  # 31 px after the step: gap 1 px
    park(env, [1, 2], avoid=[pos(env, 0)])
    _, _, terminated, truncated, info = env.step(np.array([SLOW] * 3))
    assert not terminated and not truncated and info["outcome"] == "running"
    assert np.all(info["reward_terms"]["collision"] == 0)


def test_uav_uav_hit_terminates_with_collision_uav():
    env = fresh(0)
    a, c = safe_spots(env, 2)
    put(env, 0, a, 5.0, 0.0)  # heading +x
    put(env, 1, a + (28.0, 0.0), 5.0, math.pi)  # heading -x: 28 -> 18 px apart, overlap (10 + 10 = 20)
    put(env, 2, c, 5.0, 0.0)
    _, _, terminated, truncated, info = env.step(np.array([SLOW] * 3))
    assert terminated and not truncated
    assert info["outcome"] == "collision_uav"
    np.testing.assert_array_equal(info["reward_terms"]["collision"], [-150.0, -150.0, 0.0])


def test_reaching_target_is_success():
    env = fresh(0)
    approach(env, 0, env.layout["target"], 42.0)  # 37 px from the centre after the step: inside the 40 px target
    park(env, [1, 2], avoid=[pos(env, 0)])
    _, reward, terminated, truncated, info = env.step(np.array([SLOW] * 3))
    assert terminated and not truncated
    assert info["outcome"] == "success"
    np.testing.assert_array_equal(info["reward_terms"]["completion"], [200.0, 0.0, 0.0])
    np.testing.assert_array_equal(info["reward_terms"]["task_completion"], [50.0, 50.0, 50.0])
    assert reward > 250 / 15  # 200 + 3 * 50 over 15, plus small shaping terms


def test_collision_in_the_same_step_as_reaching_counts_as_collision():
    env = fresh(0)
    approach(env, 0, env.layout["target"], 42.0)
    approach(env, 1, env.layout["obstacles"][2], 31.0)
    park(env, [2], avoid=[pos(env, 0), pos(env, 1)])
    _, _, terminated, truncated, info = env.step(np.array([SLOW] * 3))
    assert terminated and not truncated
    assert info["outcome"] == "collision_obstacle"
    np.testing.assert_array_equal(info["reward_terms"]["collision"], [0.0, -150.0, 0.0])
    np.testing.assert_array_equal(info["reward_terms"]["task_completion"], [0.0, 0.0, 0.0])

    env = fresh(0)  # the same with a UAV-UAV collision
    approach(env, 0, env.layout["target"], 42.0)
    a = safe_spots(env, 1, avoid=[pos(env, 0)])[0]
    put(env, 1, a, 5.0, 0.0)
    put(env, 2, a + (28.0, 0.0), 5.0, math.pi)
    _, _, terminated, _, info = env.step(np.array([SLOW] * 3))
    assert terminated and info["outcome"] == "collision_uav"


def test_step_limit_truncates_with_timeout():
    env = fresh(0, max_steps=3)
    park(env, [0, 1, 2])
    for t in range(1, 4):
        _, _, terminated, truncated, info = env.step(np.array([SLOW] * 3))
        assert not terminated
        assert truncated == (t == 3)
        assert info["outcome"] == ("timeout" if t == 3 else "running")


# ---------------------------------------------------------------------- action mapping
def test_action_mapping_speed_and_turn():
    env = fresh(0, max_steps=50)
    park(env, [0, 1, 2])
    for i in range(3):
        put(env, i, pos(env, i), 20.0, 0.0)
    hold = np.zeros((3, 2))

    start = pos(env, 0).copy()

    def act(row0, speed=None):  # one step from the same safe spot, keeping speed (unless given) and heading
        _, _, v, psi = env.layout["uavs"][0]
        put(env, 0, start, v if speed is None else speed, psi)
        a = hold.copy()
        a[0] = row0
        return env.step(a)[4]["uav_state"][0]

    x, y, v, psi = act([1.0, 0.0])  # +5 px/step
    assert v == 25.0 and psi == 0.0
    np.testing.assert_allclose([x, y], start + (25.0, 0.0))
    assert act([1.0, 0.0])[2] == 30.0
    assert act([1.0, 0.0])[2] == 30.0  # capped at v_max
    assert act([3.0, 0.0])[2] == 30.0  # |a| > 1 is clipped
    assert act([-7.0, 0.0])[2] == 25.0  # clipped to -1: -5 px/step
    assert math.isclose(act([0.0, 1.0])[3], math.pi / 6)
    assert math.isclose(act([0.0, -1.0])[3], 0.0, abs_tol=1e-12)
    assert math.isclose(act([0.0, -4.0])[3], -math.pi / 6)  # clipped turn
    assert math.isclose(act([0.0, 0.5])[3], -math.pi / 12)  # half a turn: pi/12
    assert act([-1.0, 0.0], speed=7.0)[2] == 5.0  # floored at v_min


def test_heading_wraps_to_minus_pi_pi():
    env = fresh(0, max_steps=5)
    park(env, [0, 1, 2])
    put(env, 0, pos(env, 0), env.params.speed_min, 3.0)
    psi = env.step(np.array([[0.0, 1.0], [0.0, 0.0], [0.0, 0.0]]))[4]["uav_state"][0, 3]
    assert math.isclose(psi, 3.0 + math.pi / 6 - 2 * math.pi)


def test_speed_stays_within_bounds_under_random_and_oversized_actions():
    env = MultiUAVEnv()
    rng = np.random.default_rng(1)
    for seed in range(10):
        env.reset(seed=seed)
        while True:
            _, _, terminated, truncated, info = env.step(rng.uniform(-3, 3, (3, 2)))
            v = info["uav_state"][:, 2]
            assert np.all((v >= 5.0) & (v <= 30.0))
            assert np.all(np.abs(info["uav_state"][:, 3]) <= math.pi)
            if terminated or truncated:
                break


@pytest.mark.parametrize("bad", [np.zeros(6), np.zeros((3, 3)), np.zeros((2, 2)), [[0.0, 0.0]]])
def test_wrong_action_shape_raises(bad):
    env = fresh(0)
    with pytest.raises(ValueError, match="shape"):
        env.step(bad)


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_non_finite_action_raises(value):
    env = fresh(0)
    a = np.zeros((3, 2))
    a[1, 0] = value
    with pytest.raises(ValueError, match="non-finite"):
        env.step(a)


def test_a_layout_given_to_reset_is_the_episode_s_and_round_trips():
    env = fresh(4)
    obs, info = env.reset(seed=4)
    layout = env.layout
    again, info_again = MultiUAVEnv().reset(options={"layout": layout})
    np.testing.assert_array_equal(again, obs)  # the same scene, drawn or given, observes the same
    assert same_info(info, info_again)
    layout["uavs"][0] = [123.0, 234.0, 11.0, 0.5]
    env.reset(options={"layout": layout})
    np.testing.assert_array_equal(env.layout["uavs"][0], [123.0, 234.0, 11.0, 0.5])
    env.layout["uavs"][0, 0] = 0.0  # a copy: writing it moves nothing
    assert env.layout["uavs"][0, 0] == 123.0


@pytest.mark.parametrize(
    "change, message",
    [
        (lambda d: d.pop("target"), "layout: no 'target', expected keys target, obstacles, uavs"),
        (
            lambda d: d.update(obstacles=d["obstacles"][:4]),
            r"layout.obstacles: got .* shape \(5, 2\)",
        ),
        (
            lambda d: d["uavs"].__setitem__((1, 2), np.nan),
            r"layout.uavs: got .* shape \(3, 4\)",
        ),
    ],
)
def test_a_bad_layout_is_refused_naming_the_key(change, message):
    env = fresh(0)
    layout = env.layout
    change(layout)
    with pytest.raises(ValueError, match=message):
        env.reset(options={"layout": layout})
