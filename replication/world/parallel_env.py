"""A PettingZoo ``ParallelEnv`` view of the multi-UAV world, for users of that API.

It wraps the same core ``replication.world.env.MultiUAVEnv`` (dynamics, rewards, termination and seeding are
that env's; see its docstring for the full specification) and only re-shapes its inputs and outputs
per agent.

## Agents
``uav_0`` .. ``uav_{N-1}`` (N = ``n_uavs``, 3 by default); all of them start and end every episode together.

## Spaces
Per agent: observation ``Box(-1, 1, (obs_dim,), float32)`` (row i of the core env's observation, 31 values by
default); action ``Box(-1, 1, (2,), float32)``, [speed_change, turn_rate] scaled by 5 px/step and pi/6 rad/step.
``state()`` is the joint observation, flattened: ``Box(-1, 1, (N * obs_dim,), float32)``.

## Rewards, ends and infos
Every agent receives the team reward (the core env's scalar: the sum of all UAVs' terms divided by 15), so
the task is fully cooperative. ``terminations[a]`` / ``truncations[a]`` are the core env's flags, the same for
all agents; after either, ``agents`` is empty until ``reset``. ``infos[a]`` holds that UAV's own reward terms
(``reward_terms``: term -> float, before the divisor), its ``uav_state`` [x, y, v, psi], and the shared
``outcome`` and ``coverage``.

## Arguments
``MultiUAVParallelEnv(params=EnvParams(...) | None, config=env mapping | None, render_mode=None | "rgb_array")``
or ``parallel_env(...)`` with the same arguments.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from replication.world.env import MultiUAVEnv
from replication.world.params import EnvParams


class MultiUAVParallelEnv(ParallelEnv):
    """The multi-UAV world as N cooperating PettingZoo agents sharing one team reward (see the module doc)."""

    metadata = {
        "name": "multi_uav_v0",
        "render_modes": list(MultiUAVEnv.metadata["render_modes"]),
        "render_fps": MultiUAVEnv.metadata["render_fps"],
        "is_parallelizable": True,
    }

    def __init__(
        self,
        params: EnvParams | None = None,
        config: Mapping[str, Any] | None = None,
        render_mode: str | None = None,
    ):
        self.core = MultiUAVEnv(params=params, config=config, render_mode=render_mode)
        self.render_mode = render_mode
        n, obs_dim = self.core.observation_space.shape
        act_dim = self.core.action_space.shape[1]
        self.possible_agents = [f"uav_{i}" for i in range(n)]
        self.agents: list[str] = []
        self._index = {agent: i for i, agent in enumerate(self.possible_agents)}
        # One space object per agent, returned as is on every call (so seeding a space sticks).
        self.observation_spaces = {
            a: spaces.Box(-1.0, 1.0, shape=(obs_dim,), dtype=np.float32) for a in self.possible_agents
        }
        self.action_spaces = {
            a: spaces.Box(-1.0, 1.0, shape=(act_dim,), dtype=np.float32) for a in self.possible_agents
        }
        self.state_space = spaces.Box(-1.0, 1.0, shape=(n * obs_dim,), dtype=np.float32)
        self._joint_obs = np.zeros((n, obs_dim), dtype=np.float32)

    @property
    def params(self) -> EnvParams:
        return self.core.params

    def observation_space(self, agent: str) -> spaces.Box:
        return self.observation_spaces[agent]

    def action_space(self, agent: str) -> spaces.Box:
        return self.action_spaces[agent]

    def _per_agent(self, obs: np.ndarray, info: dict) -> tuple[dict, dict]:
        self._joint_obs = obs
        observations = {a: obs[i] for a, i in self._index.items()}
        infos = {
            a: {
                "reward_terms": {term: float(values[i]) for term, values in info["reward_terms"].items()},
                "uav_state": info["uav_state"][i],
                "outcome": info["outcome"],
                "coverage": info["coverage"],
            }
            for a, i in self._index.items()
        }
        return observations, infos

    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[dict, dict]:
        obs, info = self.core.reset(seed=seed, options=options)
        self.agents = list(self.possible_agents)
        return self._per_agent(obs, info)

    def step(self, actions: Mapping[str, Any]) -> tuple[dict, dict, dict, dict, dict]:
        if not self.agents:
            raise RuntimeError("step() called with no live agents: the episode ended, call reset()")
        missing = [a for a in self.agents if a not in actions]
        unknown = [a for a in actions if a not in self._index]
        if missing or unknown:
            raise ValueError(
                f"actions: got keys {sorted(actions)}, expected exactly {self.agents}"
                + (f" (missing {missing})" if missing else "")
                + (f" (unknown {unknown})" if unknown else "")
            )
        joint = np.stack([np.asarray(actions[a], dtype=np.float32) for a in self.possible_agents])
        obs, reward, terminated, truncated, info = self.core.step(joint)
        observations, infos = self._per_agent(obs, info)
        rewards = dict.fromkeys(self.possible_agents, float(reward))
        terminations = dict.fromkeys(self.possible_agents, bool(terminated))
        truncations = dict.fromkeys(self.possible_agents, bool(truncated))
        if terminated or truncated:
            self.agents = []
        return observations, rewards, terminations, truncations, infos

    def state(self) -> np.ndarray:
        """The joint observation of all UAVs, flattened (what a centralised critic sees)."""
        return self._joint_obs.reshape(-1).copy()

    def render(self):
        return self.core.render()

    def close(self) -> None:
        self.core.close()


def parallel_env(**kwargs) -> MultiUAVParallelEnv:
    """PettingZoo-style constructor: ``parallel_env(params=..., config=..., render_mode=...)``."""
    return MultiUAVParallelEnv(**kwargs)
