"""FLOPs of one SAC update round (critic step, actor step, Polyak), counted by torch's ``FlopCounterMode`` on an
agent of its own: the unit of the compute claim, which every run of the UAV world records in its provenance.json."""

from __future__ import annotations

from collections.abc import Callable, Mapping

import gymnasium as gym
import torch
from torch.utils.flop_counter import FlopCounterMode

from replication.learn.sac import SAC, SACParams
from replication.learn.train import critic_design_inputs


def update_round(agent: SAC, batch: tuple[torch.Tensor, ...]) -> Callable[[], None]:
    """One update round of ``agent`` on ``batch``, as a call (what the benchmark times and this module counts)."""

    def update():
        agent.update_critic(*batch)
        agent.update_actor(batch[0])
        agent.update_target()

    return update


def random_batch(batch: int, n: int, obs_dim: int, act_dim: int) -> tuple[torch.Tensor, ...]:
    """A replay batch of the right shapes (the values do not matter for timing or FLOP counts)."""
    return (
        torch.rand(batch, n, obs_dim) * 2 - 1,
        torch.rand(batch, n, act_dim) * 2 - 1,
        torch.randn(batch),
        torch.rand(batch, n, obs_dim) * 2 - 1,
        torch.zeros(batch),
    )


def update_gflop(
    variant: str, n: int, obs_dim: int, act_dim: int, params: SACParams, design_inputs: Mapping | None = None
) -> float:
    """GFLOP of one update round at these sizes; deterministic. ``design_inputs``: what the critic designs take from
    the world (``train.critic_design_inputs``), for a config that uses them. The caller's torch stream is left as
    it was (a training process counts its own update)."""
    with torch.random.fork_rng():
        agent = SAC(variant, n, obs_dim, act_dim, params, **(design_inputs or {}))
        with FlopCounterMode(display=False) as flops:
            update_round(agent, random_batch(params.batch_size, n, obs_dim, act_dim))()
    return flops.get_total_flops() / 1e9


def round_gflop(variant: str, sac: Mapping, env: gym.Env) -> float:
    """GFLOP of one of a run's update rounds: the update at ``sac``'s sizes in ``env`` (with what its critic designs
    take from it), K times for K critic and K actor steps a round (``sac.critic_updates`` = ``sac.actor_updates`` =
    K); with K_critic != K_actor the larger K is counted (an upper bound)."""
    (n, obs_dim), act_dim = env.observation_space.shape, env.action_space.shape[1]
    steps = max(sac["critic_updates"], sac["actor_updates"])
    params = SACParams.from_config(sac)
    return steps * update_gflop(variant, n, obs_dim, act_dim, params, critic_design_inputs(env))
