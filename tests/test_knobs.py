"""Assumption knobs: each default is today's behaviour and each alternative changes what it says it changes.

That a default keeps the bytes of the runs made before its knob existed is the smoke fingerprint's check
(test_fingerprint: every smoke run's files against tests/fingerprint/, on any x86-64 CPU with AVX2)."""

import math

import numpy as np
import pandas as pd
import pytest
import torch

from replication import config
from replication.contracts import DIAGNOSTIC_COLUMNS
from replication.learn import train
from replication.learn.replay import ReplayBuffer
from replication.world.env import MultiUAVEnv
from replication.world.params import EnvParams, RewardParams


def test_the_config_defaults_are_today_s_behaviour():
    cfg = config.load(["config.yaml"])
    assert cfg["env"]["obstacle_order"] == "placement" and cfg["env"]["lethal_walls"] is False
    assert cfg["env"]["reward"]["motion_reward"] == "commanded"
    assert cfg["sac"]["reward_assignment"] == "team" and cfg["exploration"]["noise_placement"] == "after_tanh"
    assert EnvParams.from_config(cfg["env"]) == EnvParams()


def pinned_at_wall(**params) -> MultiUAVEnv:
    """UAV 0 at the left wall heading into it at full speed; the others parked far from everything."""
    env = MultiUAVEnv(params=EnvParams(**params))
    layout = {
        "target": [700.0, 560.0],
        "obstacles": [[700.0, 100.0 + 90 * k] for k in range(5)],
        "uavs": [[10.0, 300.0, 30.0, math.pi], [300.0, 150.0, 5.0, 0.0], [300.0, 450.0, 5.0, 0.0]],
    }
    env.reset(seed=0, options={"layout": layout})
    return env


def test_displacement_motion_reward_pays_nothing_for_pushing_into_a_wall():
    hold = np.array([[0.0, 0.0], [-1.0, 0.0], [-1.0, 0.0]], dtype=np.float32)
    commanded = pinned_at_wall().step(hold)[4]["reward_terms"]
    moved = pinned_at_wall(reward=RewardParams(motion_reward="displacement")).step(hold)[4]["reward_terms"]
    assert commanded["movement"][0] == pytest.approx(1.5) and moved["movement"][0] == 0.0
    assert moved["speed"][0] < commanded["speed"][0]
    assert moved["movement"][1] == pytest.approx(commanded["movement"][1])  # a free UAV moves as commanded


def test_lethal_walls_end_the_episode_as_a_wall_collision():
    hold = np.zeros((3, 2), dtype=np.float32)
    _, _, terminated, _, info = pinned_at_wall().step(hold)
    assert not terminated and info["wall_contact"][0]
    _, _, terminated, _, info = pinned_at_wall(lethal_walls=True).step(hold)
    assert terminated and info["outcome"] == "collision_wall"
    assert info["reward_terms"]["collision"].tolist() == [-150.0, 0.0, 0.0]


def test_nearest_first_obstacle_order_sorts_each_uav_s_obstacles_by_gap():
    placement, nearest = MultiUAVEnv(), MultiUAVEnv(params=EnvParams(obstacle_order="nearest"))
    a, _ = placement.reset(seed=11)
    b, _ = nearest.reset(seed=11)
    gaps_a, gaps_b = a[:, 18:23], b[:, 18:23]
    assert (np.diff(gaps_b, axis=1) >= 0).all() and not (np.diff(gaps_a, axis=1) >= 0).all()
    assert np.allclose(np.sort(gaps_a, axis=1), gaps_b)
    order = np.argsort(gaps_a, axis=1, kind="stable")
    offsets_a = a[:, 8:18].reshape(3, 5, 2)
    assert np.allclose(np.take_along_axis(offsets_a, order[..., None], axis=1), b[:, 8:18].reshape(3, 5, 2))
    assert np.array_equal(a[:, :8], b[:, :8]) and np.array_equal(a[:, 23:], b[:, 23:])


def test_agent_rewards_sum_to_the_team_reward_and_reach_each_agent_s_target():
    env = MultiUAVEnv()
    env.reset(seed=2)
    _, reward, _, _, info = env.step(np.zeros((3, 2), dtype=np.float32))
    assert info["agent_rewards"].shape == (3,) and info["agent_rewards"].sum() == pytest.approx(reward)
    buffer = ReplayBuffer(8, 3, env.params.obs_dim, 2, per_agent_reward=True)
    obs = np.zeros((3, env.params.obs_dim), dtype=np.float32)
    buffer.add(obs, np.zeros((3, 2)), info["agent_rewards"], obs, True)
    reward_batch = buffer.sample(np.random.default_rng(0), 4)[2]
    assert reward_batch.shape == (4, 3)
    trainer = train.Trainer(_smoke({"sac": {"reward_assignment": "per_agent"}}), "baseline", 0)
    y = trainer.agent.td_target(reward_batch, torch.from_numpy(np.stack([obs] * 4)), torch.ones(4))
    assert torch.allclose(y, trainer.agent.params.reward_scale * reward_batch)  # terminated: no bootstrap


def _smoke(overlay: dict) -> dict:
    return config.validate(config.deep_merge(config.load(["config.yaml", "tests/smoke.yaml"]), overlay))


@pytest.mark.parametrize("placement", ["after_tanh", "before_tanh"])
def test_noise_placement_decides_whether_noisy_actions_saturate(placement):
    cfg = _smoke({"exploration": {"noise_placement": placement, "noise_std": 3.0, "pulse_prob": 0.0}})
    trainer = train.Trainer(cfg, "baseline", 0)
    trainer.env_steps = cfg["sac"]["warmup_steps"]  # past the warm-up: the policy acts
    obs, _ = trainer.env.reset(seed=0)
    actions = np.concatenate([trainer._train_action(obs) for _ in range(200)])
    saturated = np.isclose(np.abs(actions), 1.0).mean()
    assert (saturated > 0.3) if placement == "after_tanh" else (saturated < 0.05)


@pytest.mark.slow
def test_diagnostics_csv_has_one_row_per_episode_with_the_contracted_columns(smoke_runs, smoke_cfg):
    for (variant, seed), run in smoke_runs.items():
        diagnostics = pd.read_csv(run / "diagnostics.csv")
        assert list(diagnostics.columns) == [*DIAGNOSTIC_COLUMNS, "action_abs_0", "action_abs_1"]
        assert diagnostics["episode"].tolist() == list(range(1, smoke_cfg["sac"]["episodes"] + 1))
        assert (diagnostics[["variant", "seed"]] == [variant, seed]).all().all()
        assert diagnostics["wall_share"].between(0, 1).all()
        assert diagnostics[["action_abs_0", "action_abs_1"]].stack().between(0, 1).all()
        learned = diagnostics.dropna(subset=["q_mean"])
        assert len(learned) > 0 and np.isfinite(learned["log_prob_mean"]).all()


def test_heading_frame_puts_what_lies_ahead_on_the_forward_axis():
    world, ego = MultiUAVEnv(), MultiUAVEnv(params=EnvParams(observation_frame="heading"))
    a, info = world.reset(seed=5)
    b, _ = ego.reset(seed=5)
    state, target = info["uav_state"], info["target"]
    to_target = target[:2] - state[:, :2]
    heading = np.stack([np.cos(state[:, 3]), np.sin(state[:, 3])], axis=1)
    forward = (to_target * heading).sum(axis=1) / np.hypot(800, 600)
    assert np.allclose(b[:, 5], forward, atol=1e-6)
    assert np.allclose(np.hypot(b[:, 5], b[:, 6]), np.hypot(*to_target.T) / np.hypot(800, 600), atol=1e-6)
    assert np.array_equal(a[:, :5], b[:, :5]) and np.array_equal(a[:, 18:23], b[:, 18:23])  # own block, gaps


def test_obstacle_gap_scale_spreads_the_near_gaps_over_the_whole_range():
    env = MultiUAVEnv(params=EnvParams(obstacle_gap_scale=100.0))
    obs, _ = env.reset(seed=5)
    layout, p = env.layout, env.params
    centres = np.hypot(*(layout["uavs"][:, None, :2] - layout["obstacles"][None]).transpose(2, 0, 1))
    gaps_px = centres - p.obstacle_radius - p.uav_radius
    assert np.allclose(obs[:, 18:23], np.minimum(gaps_px / 100.0, 1.0), atol=1e-6)
    assert obs[:, 18:23].max() == 1.0
