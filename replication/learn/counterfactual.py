"""Counterfactual transitions (``train.counterfactual_actions``, a departure): from a state the training flew, the
step one UAV's other action would have made, with the others' actions as flown, stored in the replay but not flown.

The simulator is the model (Dyna's simulated experience, Sutton 1990): a second env is reset to the episode's layout
and replayed through the actions flown before the step, which the env's determinism returns to the flown state
(checked against the observation), then stepped with the other action. The critic so sees the actions beside the
policy's at the states the policy visits, where the bench finds it blind to them, without the policy flying them.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from typing import Any, NamedTuple

import numpy as np


class Counterfactual(NamedTuple):
    """One step that was not flown: the joint action with one UAV's replaced, and what the env gave for it."""

    action: np.ndarray
    reward: Any
    next_obs: np.ndarray
    terminated: bool
    info: dict


def counterfactual_steps(
    env, env_seed: int, flown: Sequence[np.ndarray], obs: np.ndarray, action: np.ndarray, rng, count: int
) -> Iterator[Counterfactual]:
    """``count`` counterfactuals of the step about to fly ``action`` from ``obs``, the state ``env_seed``'s layout
    reaches through ``flown``; each replaces the action of one UAV drawn uniformly by a uniform draw on the box."""
    n_agents, act_dim = action.shape
    for _ in range(count):
        other = action.copy()
        other[rng.integers(n_agents)] = rng.uniform(-1.0, 1.0, act_dim)
        replayed, _ = env.reset(seed=env_seed)
        for past in flown:
            replayed = env.step(past)[0]
        if not np.array_equal(replayed, obs):
            raise RuntimeError(f"env seed {env_seed}: replaying {len(flown)} flown actions did not return to the state")
        next_obs, reward, terminated, _, info = env.step(other)
        yield Counterfactual(other, reward, next_obs, terminated, info)
