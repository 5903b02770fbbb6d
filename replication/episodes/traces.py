"""Evaluation episodes of a trained run, step by step: what the recordings and the episode figures show.

``load_run`` rebuilds a run's agent from ``model.pt`` and checks it against the env of the config;
``trace_episode`` rolls one deterministic-policy episode on a held-out env seed (``learn.evaluate.rollout``,
the evaluation's own loop) and keeps every step. The geometry of a trace (edge gaps, near collisions, the
target reached) is computed here once, for the recording's events and the attention figure's markers alike.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import torch

from replication.contracts import MODEL_FILE
from replication.errors import ModelError
from replication.learn.model import load_model, require_team
from replication.learn.sac import SAC
from replication.learn.train import rollout, uav_env_factory
from replication.world import rewards
from replication.world.env import MultiUAVEnv
from replication.world.params import EnvParams


@dataclasses.dataclass
class EpisodeTrace:
    """One deterministic evaluation episode, step by step (index t-1 holds transition t)."""

    env_seed: int
    start_state: np.ndarray  # (N, 4): x, y, v, psi of s_0
    target: np.ndarray  # [x, y, r]
    obstacles: np.ndarray  # (M, 3)
    states: np.ndarray  # (T, N, 4): s_1..s_T
    obs_before: np.ndarray  # (T, N, obs_dim): o_0..o_{T-1}, what each action was chosen from
    actions: np.ndarray  # (T, N, act_dim)
    team_reward: np.ndarray  # (T,)
    terms: dict[str, np.ndarray]  # term -> (T, N), before the divisor
    outcome: str
    episode_return: float

    @property
    def steps(self) -> int:
        return len(self.states)

    @property
    def positions(self) -> np.ndarray:
        """(T + 1, N, 2): s_0..s_T positions."""
        return np.concatenate((self.start_state[None, :, :2], self.states[:, :, :2]))


@dataclasses.dataclass(frozen=True)
class LoadedRun:
    """A run's agent with the env it is rolled in."""

    agent: SAC
    env: MultiUAVEnv
    model_path: Path
    params: EnvParams


def load_run(cfg: Mapping, run_dir: str | Path, variant: str | None = None) -> LoadedRun:
    """The run's model checked against the env built from ``cfg`` (and against ``variant`` if given)."""
    model_path = Path(run_dir) / MODEL_FILE
    env = uav_env_factory(cfg, judging=True)()
    n_agents, obs_dim = env.observation_space.shape
    agent = load_model(model_path)  # ModelError for a missing or unreadable file
    if variant is not None and agent.variant != variant:
        raise ModelError(f"model file {model_path} is a {agent.variant!r} model, but --variant {variant} was given")
    p, shape = env.params, agent.shape
    require_team(model_path, agent, n_agents, p.n_obstacles, obs_dim, "use the config the run was trained with")
    if shape["act_dim"] != env.action_space.shape[1]:
        raise ModelError(
            f"model file {model_path} has action size {shape['act_dim']}, the env expects {env.action_space.shape[1]}"
        )
    return LoadedRun(agent, env, model_path, env.params)


def trace_episode(agent: SAC, env, env_seed: int) -> EpisodeTrace:
    """Roll one episode with ``train.rollout`` (deterministic actions) and keep every step."""
    obs0, info0 = env.reset(seed=env_seed)  # rollout resets with the same seed: the same s_0
    prev = [obs0]
    states, obs_before, actions, team, terms = [], [], [], [], []

    def on_step(t, obs, action, reward, info):
        obs_before.append(prev[0])
        prev[0] = obs
        states.append(info["uav_state"])
        actions.append(np.asarray(action, dtype=np.float32))
        team.append(reward)
        terms.append(np.stack([info["reward_terms"][name] for name in rewards.TERM_NAMES]))

    total, steps, info = rollout(agent, env, env_seed, on_step)
    stacked = np.stack(terms)  # (T, terms, N)
    return EpisodeTrace(
        env_seed=env_seed,
        start_state=info0["uav_state"],
        target=info0["target"],
        obstacles=info0["obstacles"],
        states=np.stack(states),
        obs_before=np.stack(obs_before),
        actions=np.stack(actions),
        team_reward=np.asarray(team),
        terms={name: stacked[:, k] for k, name in enumerate(rewards.TERM_NAMES)},
        outcome=info["outcome"],
        episode_return=total,
    )


@torch.no_grad()
def attention_weights(agent: SAC, trace: EpisodeTrace) -> np.ndarray | None:
    """(T, heads, N, N): weight of query UAV i on UAV j at each step (online critic, twin 0); None for baseline."""
    obs = torch.from_numpy(np.ascontiguousarray(trace.obs_before, dtype=np.float32))
    act = torch.from_numpy(np.ascontiguousarray(trace.actions, dtype=np.float32))
    _, weights = agent.critic(obs, act, need_weights=True)
    return None if weights is None else weights[0].numpy().astype(np.float64)


def edge_gaps(params, trace: EpisodeTrace) -> tuple[np.ndarray, np.ndarray]:
    """Edge-to-edge gaps (px) at s_1..s_T: to each obstacle (T, N, M) and to each UAV (T, N, N; inf on i=j)."""
    pos = trace.states[:, :, :2]
    obstacles = trace.obstacles
    d_obs = np.hypot(*np.moveaxis(pos[:, :, None, :] - obstacles[None, None, :, :2], -1, 0))
    gap_obs = d_obs - obstacles[None, None, :, 2] - params.uav_radius
    d_uav = np.hypot(*np.moveaxis(pos[:, :, None, :] - pos[:, None, :, :], -1, 0))
    gap_uav = d_uav - 2 * params.uav_radius
    n = pos.shape[1]
    gap_uav[:, np.arange(n), np.arange(n)] = np.inf
    return gap_obs, gap_uav


def nearest_gaps(params, trace: EpisodeTrace) -> np.ndarray:
    """(T, N): each UAV's smallest edge-to-edge gap (px) to any obstacle or other UAV at s_1..s_T."""
    gap_obs, gap_uav = edge_gaps(params, trace)
    return np.minimum(gap_obs.min(axis=2, initial=np.inf), gap_uav.min(axis=2))


def inside_target(trace: EpisodeTrace) -> np.ndarray:
    """(T, N): whether each UAV's centre is inside the target circle at s_1..s_T."""
    dist = np.hypot(*np.moveaxis(trace.states[:, :, :2] - trace.target[None, None, :2], -1, 0))
    return dist < trace.target[2]
