"""The PettingZoo ParallelEnv adapter: API conformance and agreement with the core env."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

from replication.world import rewards
from replication.world.env import MultiUAVEnv
from replication.world.parallel_env import MultiUAVParallelEnv, parallel_env
from replication.world.params import EnvParams


def test_parallel_api_test_passes_without_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        parallel_api_test(MultiUAVParallelEnv(), num_cycles=1000)
        parallel_api_test(parallel_env(params=EnvParams(max_steps=4)), num_cycles=1000)  # ends by truncation


def test_metadata_agents_and_spaces():
    env = MultiUAVParallelEnv()
    assert env.metadata["name"] == "multi_uav_v0"
    assert env.possible_agents == ["uav_0", "uav_1", "uav_2"]
    assert env.agents == []
    for agent in env.possible_agents:
        assert env.observation_space(agent).shape == (31,)
        assert env.action_space(agent).shape == (2,)
        assert env.action_space(agent).low.min() == -1.0 and env.action_space(agent).high.max() == 1.0
    assert env.observation_space("uav_0") is not env.observation_space("uav_1")


def test_matches_core_env_step_for_step():
    par, core = MultiUAVParallelEnv(), MultiUAVEnv()
    obs, infos = par.reset(seed=4)
    core_obs, _ = core.reset(seed=4)
    assert par.agents == par.possible_agents
    np.testing.assert_array_equal(np.stack([obs[a] for a in par.possible_agents]), core_obs)
    np.testing.assert_array_equal(par.state(), core_obs.reshape(-1))
    rng = np.random.default_rng(0)
    while True:
        joint = rng.uniform(-1, 1, (3, 2)).astype(np.float32)
        obs, rew, term, trunc, infos = par.step({a: joint[i] for i, a in enumerate(par.possible_agents)})
        core_obs, reward, terminated, truncated, info = core.step(joint)
        for i, agent in enumerate(par.possible_agents):
            np.testing.assert_array_equal(obs[agent], core_obs[i])
            assert rew[agent] == reward  # the shared team reward
            assert term[agent] == terminated and trunc[agent] == truncated
            assert tuple(infos[agent]["reward_terms"]) == rewards.TERM_NAMES
            for name, values in info["reward_terms"].items():
                assert infos[agent]["reward_terms"][name] == values[i]  # this UAV's own terms
            np.testing.assert_array_equal(infos[agent]["uav_state"], info["uav_state"][i])
            assert infos[agent]["outcome"] == info["outcome"]
        if terminated or truncated:
            break
    assert par.agents == []
    with pytest.raises(RuntimeError):
        par.step({})


def test_bad_action_dicts_raise():
    env = MultiUAVParallelEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="missing"):
        env.step({"uav_0": np.zeros(2), "uav_1": np.zeros(2)})
    with pytest.raises(ValueError, match="unknown"):
        env.step({a: np.zeros(2) for a in [*env.possible_agents, "uav_9"]})
    with pytest.raises(ValueError, match="non-finite"):
        env.step({a: np.array([np.nan, 0.0]) for a in env.possible_agents})


def test_render_passes_through():
    env = MultiUAVParallelEnv(render_mode="rgb_array")
    env.reset(seed=0)
    assert env.render().shape == (600, 800, 3)
