"""Counterfactual transitions (``train.counterfactual_actions``, a departure): from a state the training flew, the
step one UAV's other action would have made, with the others' actions as flown, stored in the replay but not flown.

The simulator is the model (Dyna's simulated experience, Sutton 1990): a second env is reset to the episode's layout
and replayed through the actions flown before the step, which the env's determinism returns to the flown state
(checked against the observation), then stepped with the other action. The critic so sees the actions beside the
policy's at the states the policy visits, where the bench finds it blind to them, without the policy flying them.
With ``train.counterfactual_horizon`` H > 1 each branch flies on with the training's own policy for up to H - 1 more
steps (MBPO's branched rollouts, Janner et al. 2019, with the simulator itself as the model). With
``train.crash_window_branches`` C, after an obstacle crash, every candidate of the crashing UAV's own action at each of
the last steps before it (the critic bench's argmax read) is flown on to the end, C times: where the critic bench
finds the attention critic learning the candidates' order on layouts it has not seen.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from typing import Any, NamedTuple

import numpy as np

CRASH_WINDOW_GRID = 5  # the side of the grid of a crashing UAV's own actions branched there (the bench's read)
TO_THE_END = 10**9  # a branch's horizon that only its episode's end cuts short


class Counterfactual(NamedTuple):
    """One step that was not flown: from ``obs`` (the flown state at a branch's first step, ``depth`` 0; the branch's
    own later), the joint action (at depth 0 with one UAV's replaced), and what the env gave for it."""

    obs: np.ndarray
    action: np.ndarray
    reward: Any
    next_obs: np.ndarray
    terminated: bool
    info: dict
    depth: int


def counterfactual_steps(
    env,
    env_seed: int,
    flown: Sequence[np.ndarray],
    obs: np.ndarray,
    action: np.ndarray,
    rng,
    count: int,
    horizon: int = 1,
    policy: Callable[[np.ndarray], np.ndarray] | None = None,
) -> Iterator[Counterfactual]:
    """``count`` branches off the step about to fly ``action`` from ``obs``, the state ``env_seed``'s layout reaches
    through ``flown``: each replaces the action of one UAV drawn uniformly by a uniform draw on the box, then, with a
    ``horizon`` H > 1, flies on by ``policy`` for up to H - 1 more steps (fewer where the episode ends), every step
    yielded: the critic then also learns from the states a branch reaches, whose value its first step bootstraps."""
    n_agents, act_dim = action.shape
    for _ in range(count):
        other = action.copy()
        other[rng.integers(n_agents)] = rng.uniform(-1.0, 1.0, act_dim)
        yield from branch(env, env_seed, flown, obs, other, horizon, policy)


def branch(
    env,
    env_seed: int,
    flown: Sequence[np.ndarray],
    obs: np.ndarray,
    first: np.ndarray,
    horizon: int = 1,
    policy: Callable[[np.ndarray], np.ndarray] | None = None,
) -> Iterator[Counterfactual]:
    """One branch: ``env`` reset to ``env_seed``'s layout and replayed through ``flown`` to ``obs`` (checked), stepped
    with the joint action ``first``, then flown on by ``policy`` for up to ``horizon`` - 1 more steps."""
    if horizon > 1 and policy is None:
        raise ValueError(f"a counterfactual horizon of {horizon} steps needs the policy that flies on")
    replayed, _ = env.reset(seed=env_seed)
    for past in flown:
        replayed = env.step(past)[0]
    if not np.array_equal(replayed, obs):
        raise RuntimeError(f"env seed {env_seed}: replaying {len(flown)} flown actions did not return to the state")
    state, action = obs, first
    for depth in range(horizon):
        if depth:
            action = policy(state)
        next_obs, reward, terminated, truncated, info = env.step(action)
        yield Counterfactual(state, action, reward, next_obs, terminated, info, depth)
        if terminated or truncated:
            return
        state = next_obs


def action_grid(side: int) -> np.ndarray:
    """``side`` x ``side`` actions spread evenly over a UAV's action box [-1, 1]^2, (side^2, act_dim)."""
    ticks = np.linspace(-1.0, 1.0, side, dtype=np.float32)
    return np.stack(np.meshgrid(ticks, ticks, indexing="ij"), axis=-1).reshape(-1, 2)


def candidate_count(side: int) -> int:
    """How many candidates the argmax read scores at a pair: the flown action and the ``side`` x ``side`` grid."""
    return side * side + 1


def candidate_actions(flown: np.ndarray, uav: int, side: int) -> np.ndarray:
    """The argmax read's candidate joint actions at one crash-window pair, (1 + side^2, N, act_dim): the flown one
    first, then it with UAV ``uav``'s action replaced by each of ``action_grid(side)``, the others' as flown."""
    grid = action_grid(side)
    joint = np.repeat(flown[None], candidate_count(side), axis=0)
    joint[1:, uav] = grid
    return joint
