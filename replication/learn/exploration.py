"""Exploration as Algorithm 1 flies it: the warm-up's uniform draws plus the speed bias, Gaussian noise on an
action (or on the policy's sample before its tanh), and the pulses that swap an agent's action for a uniform draw.

One home for these draws: the training, its demonstrations, the imitation reference and the soft-return
diagnosis explore alike, drawing from their generator in the same order.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from typing import Any, NamedTuple

import numpy as np


def uniform_action(rng: np.random.Generator, shape: tuple[int, ...], bias) -> np.ndarray:
    """The warm-up's action: uniform on [-1, 1] in every dimension, plus the speed bias (before clipping)."""
    return rng.uniform(-1.0, 1.0, size=shape) + bias


def with_training_noise(
    action: np.ndarray, rng: np.random.Generator, exploration: Mapping, bias, squash: bool = False
) -> np.ndarray:
    """``action`` as the training flies it: Gaussian noise (with ``squash``, ``action`` is the policy's sample
    before its tanh and the noise goes in before it), or with the pulse probability a uniform draw plus the speed
    bias; clipped to [-1, 1], float32."""
    noisy = action + rng.normal(0.0, exploration["noise_std"], size=action.shape)
    if squash:
        noisy = np.tanh(noisy)
    pulse = rng.random(len(action)) < exploration["pulse_prob"]
    flown = np.where(pulse[:, None], uniform_action(rng, action.shape, bias), noisy)
    return np.clip(flown, -1.0, 1.0).astype(np.float32)


class ScriptedStep(NamedTuple):
    """One step of a controller flown with the training's noise: what it saw, meant, flew and got."""

    obs: np.ndarray
    label: np.ndarray  # the controller's clean action
    action: np.ndarray  # the action flown
    reward: Any
    next_obs: np.ndarray
    terminated: bool
    truncated: bool
    info: Mapping


def scripted_episode(
    env, expert: Callable, env_seed: int, rng: np.random.Generator, exploration: Mapping, bias
) -> Iterator[ScriptedStep]:
    """One episode of ``expert`` on the layout ``env_seed``, flown with the training's pulse and noise on its
    action (a controller has no sample before a tanh), step by step until the episode ends."""
    obs, _ = env.reset(seed=env_seed)
    while True:
        label = expert(obs)
        action = with_training_noise(label, rng, exploration, bias)
        next_obs, reward, terminated, truncated, info = env.step(action)
        yield ScriptedStep(obs, label, action, reward, next_obs, terminated, truncated, info)
        if terminated or truncated:
            return
        obs = next_obs
