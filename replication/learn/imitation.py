"""The imitation reference: our actor's network trained to copy the ``scripted`` controller, by regression.

It asks whether the actor (same class, sizes and observation rows) can represent a good policy at all: if it
imitates ``scripted`` well, the observation is not what stops SAC, the learning is. The data are rollouts of
``scripted`` on training env seeds with the training's exploration (pulse and noise added to the action, as in
Algorithm 1's exploration), so states off the ideal path appear; each visited state is labelled with
``scripted``'s clean action (noise injection, as in DART). The budget is a SAC run's: as many env steps of data
and as many gradient steps (batches of ``sac.batch_size`` env steps, every agent's row) as it makes.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

import numpy as np
import torch
from torch.nn import functional as F

from replication.learn.actor import Actor
from replication.learn.exploration import scripted_episode
from replication.learn.seeding import derive_seed
from replication.world import controllers
from replication.world.env import MultiUAVEnv

PURPOSE = "imitation"  # its env layouts are training layouts of this purpose: none is a held-out seed


@dataclasses.dataclass(frozen=True)
class Demonstrations:
    """Visited observations (S, N, obs_dim) and the scripted controller's clean actions there (S, N, act_dim)."""

    obs: np.ndarray
    actions: np.ndarray
    episodes: int


def collect(cfg: Mapping, seed: int, samples: int) -> Demonstrations:
    """``samples`` env steps of ``scripted`` flown with the training's pulse and noise, labelled with its actions."""
    env = MultiUAVEnv(config=cfg["env"])
    expert = controllers.scripted(env.params)
    exploration = cfg["exploration"]
    bias = np.asarray(exploration["action_bias"], dtype=np.float32)
    rng = np.random.default_rng(derive_seed(seed, PURPOSE, 0))
    obs_rows, action_rows, episode = [], [], 0
    while len(obs_rows) < samples:
        steps = scripted_episode(env, expert, derive_seed(seed, PURPOSE, 1, episode), rng, exploration, bias)
        episode += 1
        for step in steps:
            obs_rows.append(step.obs)
            action_rows.append(step.label)
            if len(obs_rows) == samples:
                break
    return Demonstrations(np.stack(obs_rows), np.stack(action_rows), episode)


def fit(cfg: Mapping, data: Demonstrations, seed: int, gradient_steps: int) -> tuple[Actor, float]:
    """The actor trained for ``gradient_steps`` Adam steps on MSE(tanh(mean(o)), scripted action); final loss."""
    sac = cfg["sac"]
    torch.manual_seed(derive_seed(seed, PURPOSE, 2))
    rng = np.random.default_rng(derive_seed(seed, PURPOSE, 3))
    actor = Actor(data.obs.shape[2], data.actions.shape[2], list(sac["hidden_sizes"]))
    optimizer = torch.optim.Adam(actor.parameters(), lr=sac["actor_lr"])
    obs, actions = torch.from_numpy(data.obs), torch.from_numpy(data.actions)
    loss = torch.tensor(float("nan"))
    for _ in range(gradient_steps):
        idx = torch.from_numpy(rng.integers(0, len(obs), size=sac["batch_size"]))
        loss = F.mse_loss(actor.deterministic(obs[idx]), actions[idx])
        optimizer.zero_grad(set_to_none=True)
        loss.backward()
        optimizer.step()
    return actor, float(loss.item())
