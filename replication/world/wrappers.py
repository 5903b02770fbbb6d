"""Adapters that let a standard single-agent Gymnasium env face the multi-agent learner (N = 1)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium import spaces


class AgentAxis(gym.Wrapper):
    """Adds a leading agent axis of size 1: observations (1, obs_dim), actions (1, act_dim) in [-1, 1].

    Actions are rescaled from [-1, 1] to the wrapped env's Box bounds.
    """

    def __init__(self, env: gym.Env):
        super().__init__(env)
        obs_space, act_space = env.observation_space, env.action_space
        if not (isinstance(obs_space, spaces.Box) and isinstance(act_space, spaces.Box)):
            raise TypeError("AgentAxis needs Box observation and action spaces")
        self.observation_space = spaces.Box(
            obs_space.low.reshape(1, -1), obs_space.high.reshape(1, -1), dtype=np.float32
        )
        self.action_space = spaces.Box(-1.0, 1.0, shape=(1, act_space.shape[0]), dtype=np.float32)
        self._low, self._high = act_space.low, act_space.high

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        return np.asarray(obs, dtype=np.float32).reshape(1, -1), info

    def step(self, action):
        a = np.asarray(action, dtype=np.float64).reshape(-1)
        scaled = self._low + (a + 1.0) * 0.5 * (self._high - self._low)
        obs, reward, terminated, truncated, info = self.env.step(scaled.astype(self.env.action_space.dtype))
        return np.asarray(obs, dtype=np.float32).reshape(1, -1), reward, terminated, truncated, info
