"""One critic step as training takes it: the batch (its sampling) and SAC's update (its target and loss) in one call,
so that the critic bench (``replication.checks.critic_bench``) fits a critic exactly as SAC's training does."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import torch

from replication.learn.imitation import Demonstrations
from replication.learn.replay import ReplayBuffer
from replication.learn.sac import SAC, SACParams


def sample_batch(
    params: SACParams,
    buffer: ReplayBuffer,
    rng: np.random.Generator,
    demonstration_buffer: ReplayBuffer | None = None,
    for_critic: bool = False,
) -> dict[str, torch.Tensor]:
    """An update batch by field name: from the replay (a critic batch with ``sac.critic_terminal_share`` of terminal
    rows), or with ``sac.demonstration_share`` that share drawn from the demonstrations' own buffer (RLPD)."""
    size = params.batch_size
    share = params.critic_terminal_share if for_critic else 0.0
    if demonstration_buffer is None:
        return dict(zip(buffer.fields, buffer.sample(rng, size, share), strict=True))
    from_demonstrations = round(params.demonstration_share * size)
    online = buffer.sample(rng, size - from_demonstrations, share)
    demonstrated = demonstration_buffer.sample(rng, from_demonstrations)
    return {f: torch.cat(pair) for f, pair in zip(buffer.fields, zip(online, demonstrated, strict=True), strict=True)}


def demonstration_batch(
    demonstrations: Demonstrations, rng: np.random.Generator, size: int
) -> tuple[torch.Tensor, torch.Tensor]:
    """A uniform batch of ``size`` demonstrated (observations, scripted clean actions): the conservative gap's (and
    the actor's cloning term's) draw."""
    idx = rng.integers(0, len(demonstrations.obs), size=size)
    return torch.from_numpy(demonstrations.obs[idx]), torch.from_numpy(demonstrations.actions[idx])


def critic_step(
    agent: SAC,
    buffer: ReplayBuffer,
    rng: np.random.Generator,
    demonstration_buffer: ReplayBuffer | None = None,
    demonstration: Callable[[], tuple[torch.Tensor, torch.Tensor] | None] | None = None,
) -> tuple[float, float | None, float]:
    """Sample a critic batch, then one gradient step on the critic; returns ``SAC.update_critic``'s (loss, attention
    entropy or None, mean Q). ``demonstration`` draws the conservative gap's batch, after the critic batch."""
    batch = sample_batch(agent.params, buffer, rng, demonstration_buffer, for_critic=True)
    return agent.update_critic(**batch, demonstration=None if demonstration is None else demonstration())
