"""The shared policy: one tanh-squashed Gaussian actor for all (homogeneous) agents, input o_i only."""

from __future__ import annotations

import math

import torch
from torch import nn
from torch.nn import functional as F

LOG_STD_MIN, LOG_STD_MAX = -5.0, 2.0  # CleanRL's bounds on the pre-squash log standard deviation


class Actor(nn.Module):
    """pi(a_i | o_i): an MLP gives mean and log-std of a Gaussian; actions are tanh of a sample."""

    def __init__(self, obs_dim: int, act_dim: int, hidden_sizes: list[int]):
        super().__init__()
        sizes = [obs_dim, *hidden_sizes]
        self.hidden = nn.ModuleList(nn.Linear(a, b) for a, b in zip(sizes[:-1], sizes[1:], strict=True))
        self.head = nn.Linear(sizes[-1], 2 * act_dim)

    def _distribution(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        x = obs
        for layer in self.hidden:
            x = F.relu(layer(x))
        mean, log_std = self.head(x).chunk(2, dim=-1)
        log_std = LOG_STD_MIN + 0.5 * (LOG_STD_MAX - LOG_STD_MIN) * (torch.tanh(log_std) + 1.0)
        return mean, log_std

    def sample(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Reparameterised action in (-1, 1) and its log-probability (summed over action dims).

        The tanh correction log(1 - tanh(u)^2) is computed as 2 (log 2 - u - softplus(-2u)), which
        stays finite where the action saturates.
        """
        mean, log_std = self._distribution(obs)
        std = log_std.exp()
        noise = torch.randn_like(mean)
        u = mean + std * noise
        log_prob = (-0.5 * noise.square() - log_std - 0.5 * math.log(2 * math.pi)).sum(-1)
        log_prob = log_prob - (2.0 * (math.log(2.0) - u - F.softplus(-2.0 * u))).sum(-1)
        return torch.tanh(u), log_prob

    def sample_before_squash(self, obs: torch.Tensor) -> torch.Tensor:
        """u = mean + std * noise, the Gaussian sample that ``sample`` squashes (same draws from torch's RNG)."""
        mean, log_std = self._distribution(obs)
        return mean + log_std.exp() * torch.randn_like(mean)

    def deterministic(self, obs: torch.Tensor) -> torch.Tensor:
        """The mode of the squashed policy, tanh(mean): used for evaluation and recordings."""
        return torch.tanh(self._distribution(obs)[0])
