"""A preallocated ring buffer of multi-agent transitions (o, a, r, o', terminated), and the n-step window."""

from __future__ import annotations

import collections

import numpy as np
import torch

from replication.errors import CheckpointError


class ReplayBuffer:
    """Holds up to ``capacity`` transitions; arrays are allocated once, at full size."""

    FIELDS = ("obs", "action", "reward", "next_obs", "terminated")

    def __init__(
        self,
        capacity: int,
        n_agents: int,
        obs_dim: int,
        act_dim: int,
        per_agent_reward: bool = False,
        with_discount: bool = False,
    ):
        self.capacity = capacity
        self.obs = np.zeros((capacity, n_agents, obs_dim), dtype=np.float32)
        self.action = np.zeros((capacity, n_agents, act_dim), dtype=np.float32)
        self.reward = np.zeros((capacity, n_agents) if per_agent_reward else capacity, dtype=np.float32)
        self.next_obs = np.zeros((capacity, n_agents, obs_dim), dtype=np.float32)
        self.terminated = np.zeros(capacity, dtype=np.float32)
        # n-step transitions also keep gamma^k, k the steps each spans (fewer than n at an episode's end).
        self.fields = self.FIELDS + (("discount",) if with_discount else ())
        self.discount = np.zeros(capacity, dtype=np.float32) if with_discount else None
        self.size = 0
        self.cursor = 0

    def add(self, obs, action, reward, next_obs, terminated: bool, discount: float | None = None) -> None:
        """Store one transition; ``reward`` is the team's scalar, or (N,) per agent with ``per_agent_reward``."""
        i = self.cursor
        self.obs[i] = obs
        self.action[i] = action
        self.reward[i] = reward
        self.next_obs[i] = next_obs
        self.terminated[i] = terminated
        if self.discount is not None:
            self.discount[i] = discount
        self.cursor = (i + 1) % self.capacity
        self.size = min(self.size + 1, self.capacity)

    def sample(self, rng: np.random.Generator, batch_size: int) -> tuple[torch.Tensor, ...]:
        """A uniform batch (with replacement) as torch tensors, in ``fields`` order."""
        idx = rng.integers(0, self.size, size=batch_size)
        return tuple(torch.from_numpy(getattr(self, f)[idx]) for f in self.fields)

    def state_dict(self) -> dict:
        """The filled part only, as tensors (loadable with ``torch.load(weights_only=True)``)."""
        filled = {f: torch.from_numpy(getattr(self, f)[: self.size].copy()) for f in self.fields}
        return {"size": self.size, "cursor": self.cursor, **filled}

    def load_state_dict(self, state: dict) -> None:
        size = int(state["size"])
        if size > self.capacity:
            raise CheckpointError(f"checkpoint buffer holds {size} transitions, more than the capacity {self.capacity}")
        for f in self.fields:
            getattr(self, f)[:size] = state[f].numpy()
        self.size, self.cursor = size, int(state["cursor"])


class NStepWindow:
    """Turns an episode's one-step transitions into n-step ones (``sac.n_step``, a departure from the paper's 1).

    Transition t becomes (o_t, a_t, sum_{j<k} gamma^j r_{t+j}, o_{t+k}, terminated_{t+k}, gamma^k) with k = n, or
    fewer where the episode ends first: a termination inside the window ends the sum and masks the bootstrap, a
    truncation (the step limit) ends the sum and still bootstraps from the last observation.
    """

    def __init__(self, n: int, gamma: float):
        self.n, self.gamma = n, gamma
        self.pending: collections.deque = collections.deque()  # (obs, action, reward) not yet emitted

    def push(self, obs, action, reward, next_obs, terminated: bool, episode_over: bool) -> list[tuple]:
        """Add one step; return the transitions it completes (all pending ones when the episode is over)."""
        self.pending.append((obs, action, np.asarray(reward, dtype=np.float64)))
        if episode_over:
            out = []
            while self.pending:
                out.append(self._emit(next_obs, terminated))
            return out
        return [self._emit(next_obs, False)] if len(self.pending) == self.n else []

    def _emit(self, next_obs, terminated: bool) -> tuple:
        obs, action, _ = self.pending[0]
        total = sum(self.gamma**j * r for j, (_, _, r) in enumerate(self.pending))
        k = len(self.pending)
        self.pending.popleft()
        return obs, action, total, next_obs, terminated, self.gamma**k
