"""A preallocated ring buffer of multi-agent transitions (o, a, r, o', terminated), the n-step window, and the
Monte Carlo returns that bound a critic's target from below (``sac.mc_return_bound``)."""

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
        with_return_bound: bool = False,
        with_collided: bool = False,
        with_reached: bool = False,
        with_next_action: bool = False,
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
        # With sac.mc_return_bound: each transition's realised return, -inf until its episode has ended.
        self.fields += ("return_bound",) if with_return_bound else ()
        self.return_bound = np.zeros_like(self.reward) if with_return_bound else None
        # With sac.collision_critic / sac.completion_critic: which agents collided / reached the target (the events).
        self.fields += ("collided",) if with_collided else ()
        self.collided = np.zeros((capacity, n_agents), dtype=np.float32) if with_collided else None
        self.fields += ("reached",) if with_reached else ()
        self.reached = np.zeros((capacity, n_agents), dtype=np.float32) if with_reached else None
        # For the critic bench's policy evaluation: the fixed behaviour's action at o' (a' in the target).
        self.fields += ("next_action",) if with_next_action else ()
        self.next_action = np.zeros_like(self.action) if with_next_action else None
        self.size = 0
        self.cursor = 0

    def add(
        self,
        obs,
        action,
        reward,
        next_obs,
        terminated: bool,
        discount: float | None = None,
        collided=None,
        reached=None,
        next_action=None,
    ) -> int:
        """Store one transition and return its slot; ``reward`` is the team's scalar, or (N,) per agent with
        ``per_agent_reward``; ``collided``, ``reached`` (N,) and ``next_action`` where the buffer keeps them."""
        i = self.cursor
        self.obs[i] = obs
        self.action[i] = action
        self.reward[i] = reward
        self.next_obs[i] = next_obs
        self.terminated[i] = terminated
        if self.discount is not None:
            self.discount[i] = discount
        if self.return_bound is not None:
            self.return_bound[i] = -np.inf  # no bound until the episode's return is known
        if self.collided is not None:
            self.collided[i] = collided
        if self.reached is not None:
            self.reached[i] = reached
        if self.next_action is not None:
            self.next_action[i] = next_action
        self.cursor = (i + 1) % self.capacity
        self.size = min(self.size + 1, self.capacity)
        return i

    def set_return_bound(self, slots: list[int], returns: np.ndarray) -> None:
        """Write an ended episode's realised returns (T,) or (T, N) into the slots of its T transitions."""
        self.return_bound[slots] = returns

    def sample(
        self, rng: np.random.Generator, batch_size: int, terminal_share: float = 0.0
    ) -> tuple[torch.Tensor, ...]:
        """A batch (with replacement) as torch tensors, in ``fields`` order: uniform, or with ``terminal_share`` > 0
        (``sac.critic_terminal_share``) that share of its rows drawn uniformly from the terminal transitions."""
        terminal = np.flatnonzero(self.terminated[: self.size]) if terminal_share else ()
        from_terminal = round(terminal_share * batch_size) if len(terminal) else 0
        idx = rng.integers(0, self.size, size=batch_size - from_terminal)
        if from_terminal:
            idx = np.concatenate((idx, terminal[rng.integers(0, len(terminal), size=from_terminal)]))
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


def realised_returns(rewards: np.ndarray, gamma: float, scale: float, terminated: bool) -> np.ndarray:
    """G_t = sum_j gamma^j * scale * r_{t+j} to the episode's end, for every step t of one episode (T,) or (T, N).

    Only a terminated episode's returns are whole; a truncated one (the step limit) gets -inf, no bound, since what
    would have followed is unknown. Summed in float64 from the last step back.
    """
    returns = np.empty(np.shape(rewards), dtype=np.float64)
    if not terminated:
        returns.fill(-np.inf)
        return returns
    following = np.zeros(np.shape(rewards)[1:], dtype=np.float64)
    for t in range(len(rewards) - 1, -1, -1):
        following = scale * np.asarray(rewards[t], dtype=np.float64) + gamma * following
        returns[t] = following
    return returns
