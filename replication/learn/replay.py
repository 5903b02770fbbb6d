"""A preallocated ring buffer of multi-agent transitions (o, a, r, o', terminated)."""

from __future__ import annotations

import numpy as np
import torch

from replication.errors import CheckpointError


class ReplayBuffer:
    """Holds up to ``capacity`` transitions; arrays are allocated once, at full size."""

    FIELDS = ("obs", "action", "reward", "next_obs", "terminated")

    def __init__(self, capacity: int, n_agents: int, obs_dim: int, act_dim: int, per_agent_reward: bool = False):
        self.capacity = capacity
        self.obs = np.zeros((capacity, n_agents, obs_dim), dtype=np.float32)
        self.action = np.zeros((capacity, n_agents, act_dim), dtype=np.float32)
        self.reward = np.zeros((capacity, n_agents) if per_agent_reward else capacity, dtype=np.float32)
        self.next_obs = np.zeros((capacity, n_agents, obs_dim), dtype=np.float32)
        self.terminated = np.zeros(capacity, dtype=np.float32)
        self.size = 0
        self.cursor = 0

    def add(self, obs, action, reward, next_obs, terminated: bool) -> None:
        """Store one transition; ``reward`` is the team's scalar, or (N,) per agent with ``per_agent_reward``."""
        i = self.cursor
        self.obs[i] = obs
        self.action[i] = action
        self.reward[i] = reward
        self.next_obs[i] = next_obs
        self.terminated[i] = terminated
        self.cursor = (i + 1) % self.capacity
        self.size = min(self.size + 1, self.capacity)

    def sample(self, rng: np.random.Generator, batch_size: int) -> tuple[torch.Tensor, ...]:
        """A uniform batch (with replacement) as torch tensors, in FIELDS order."""
        idx = rng.integers(0, self.size, size=batch_size)
        return tuple(torch.from_numpy(getattr(self, f)[idx]) for f in self.FIELDS)

    def state_dict(self) -> dict:
        """The filled part only, as tensors (loadable with ``torch.load(weights_only=True)``)."""
        filled = {f: torch.from_numpy(getattr(self, f)[: self.size].copy()) for f in self.FIELDS}
        return {"size": self.size, "cursor": self.cursor, **filled}

    def load_state_dict(self, state: dict) -> None:
        size = int(state["size"])
        if size > self.capacity:
            raise CheckpointError(f"checkpoint buffer holds {size} transitions, more than the capacity {self.capacity}")
        for f in self.FIELDS:
            getattr(self, f)[:size] = state[f].numpy()
        self.size, self.cursor = size, int(state["cursor"])
