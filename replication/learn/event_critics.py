"""The return split by term: probability critics of per-agent terminal events beside the task critic.

An event critic (``sac.collision_critic``, ``sac.completion_critic``) outputs P_k(o, a)_i, the discounted probability
that agent i has the event (collides; reaches the target), fitted by binary cross-entropy to
z_i = e_i + (1 - e_i) gamma (1 - d) max_k P'_k(o', a')_i, e_i = 1 where it had the event in this transition, as the
safety critics of Srinivasan et al. (2020) and Recovery RL (Thananjeyan et al., 2021) fit theirs. The task critic is
fitted to r_i minus the events' terms, and Q_k = Q_task,k + sum_events v P_k with v = reward_scale times the event's
reward: still the return of the paper's reward. ``critic``: the event critic is built like the task critic (attention
or not); ``own``: twin MLPs on agent i's own (o_i, a_i) only, the same for every variant.
"""

from __future__ import annotations

import copy
import dataclasses
from collections.abc import Mapping

import torch
from torch import nn
from torch.nn import functional as F

from replication.errors import ConfigError
from replication.learn.critics import OwnRowCritic, make_critic

EVENTS = {"collision": "collided", "completion": "reached"}  # event -> the replay field of each agent's flags
KINDS = ("none", "critic", "own")


@dataclasses.dataclass
class EventCritic:
    """One event's probability critic and its target copy; ``reward``: what the event adds to r_i, unscaled."""

    name: str
    field: str
    reward: float
    value: float  # reward_scale * reward: what P adds to Q
    critic: nn.Module
    target: nn.Module

    def logits(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        return self.critic(obs, action)[0]

    @torch.no_grad()
    def td_target(self, flags, next_obs, next_action, bootstrap) -> torch.Tensor:
        """z (B, N): 1 where the agent had the event, else the discounted probability of the pessimistic twin."""
        following = torch.sigmoid(self.target(next_obs, next_action)[0]).amax(dim=0)
        return flags + (1.0 - flags) * bootstrap * following

    def loss(self, obs, action, flags, next_obs, next_action, bootstrap) -> tuple[torch.Tensor, torch.Tensor]:
        """(BCE of both twins against z, the detached value v * P added to Q) for one batch."""
        z = self.td_target(flags, next_obs, next_action, bootstrap)
        logits = self.logits(obs, action)
        loss = F.binary_cross_entropy_with_logits(logits, z.expand_as(logits))
        return loss, self.value * torch.sigmoid(logits.detach())


def build(params, build_args: tuple, event_rewards: Mapping[str, float] | None) -> list[EventCritic]:
    """The event critics the knobs ask for; ConfigError naming a knob whose env gives no such event."""
    n_agents, obs_dim, act_dim, hidden = build_args[1:5]
    events = []
    for name, field in EVENTS.items():
        kind = getattr(params, f"{name}_critic")
        if kind == "none":
            continue
        if not event_rewards or name not in event_rewards:
            raise ConfigError(f"sac.{name}_critic: got {kind!r}, but this env gives no {name} reward to split off")
        if kind == "own":
            critic = OwnRowCritic(n_agents, obs_dim, act_dim, hidden, layer_norm=params.critic_layer_norm)
        else:
            critic = make_critic(*build_args)
        reward = float(event_rewards[name])
        target = copy.deepcopy(critic).requires_grad_(False)
        events.append(EventCritic(name, field, reward, params.reward_scale * reward, critic, target))
    return events
