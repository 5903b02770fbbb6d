"""Under SAC's own objective, how good is a policy, and does its critic know? (issue 28, the plateau question)

SAC maximises, per agent i, the soft return sum_t gamma^t (reward_scale * r_t + alpha * H_t); a single-sample
estimate of the entropy H_t is -log pi(a_t | o_t) of the action drawn. A run's stochastic policy is rolled out
on held-out layouts in its training env, and each episode gives:
- ``reward_part`` and ``entropy_part``: the two halves of the soft return from the start, mean over agents;
- the critic's fit: at every visited step, min_k Q_k(o_t, a_t)_i against what followed, the realised
  scale * r_t + sum_{k>t} gamma^(k-t) (scale * r_k - alpha log pi_k) (Q's own target, without the entropy of
  a_t), as means (``q_predicted``, ``q_realised``, their difference ``q_bias``) and as the correlation over
  every visited step and agent (``q_corr``: does the critic tell the better states from the worse?); an
  episode cut by the step limit lacks its tail there, so its realised values are too low;
- where the actor's gradient points (``grad_to_scripted``): at every visited step, the cosine between the critic's
  gradient in the actor's loss (d Q / d a at the action drawn, through each agent's own action where
  ``sac.actor_gradient`` is ``own``) and the step from that action to the scripted controller's: +1 where the
  critic pulls each UAV the way the demonstrations fly, 0 where its pull is unrelated (mean over steps, agents).
The scripted controller flown with the training's noise (the demonstrated behaviour) gets the reward part only:
it has no log-probability.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd
import torch

from replication.errors import ConfigError
from replication.learn.exploration import scripted_episode
from replication.learn.sac import AUTO_ALPHA, SAC
from replication.learn.seeding import derive_seed
from replication.world import controllers
from replication.world.env import MultiUAVEnv

PURPOSE = "soft-return"  # the torch and numpy draws of these rollouts: their own purpose, never a run's
COLUMNS = [
    "policy",
    "outcome",
    "episodes",
    "steps",
    "reward_part",
    "entropy_part",
    "soft_return",
    "q_predicted",
    "q_realised",
    "q_bias",
    "q_corr",
    "grad_to_scripted",
]


def _objective(cfg: Mapping) -> tuple[float, float, float, bool]:
    sac = cfg["sac"]
    if sac["alpha"] == AUTO_ALPHA:
        raise ConfigError("sac.alpha: got 'auto', expected a fixed number (a learned alpha is not kept in model.pt)")
    return float(sac["gamma"]), float(sac["reward_scale"]), float(sac["alpha"]), sac["reward_assignment"] == "per_agent"


def _discounted_tail(values: np.ndarray, gamma: float) -> np.ndarray:
    """sum_{k>=t} gamma^(k-t) values_k for every t (rows: steps)."""
    out = np.zeros_like(values)
    running = np.zeros(values.shape[1:])
    for t in range(len(values) - 1, -1, -1):
        running = values[t] + gamma * running
        out[t] = running
    return out


def _rewards(reward: float, info: Mapping, n: int, per_agent: bool) -> np.ndarray:
    return np.asarray(info["agent_rewards"], dtype=float) if per_agent else np.full(n, float(reward))


def policy_episode(agent: SAC, env: MultiUAVEnv, env_seed: int, cfg: Mapping) -> dict:
    """One stochastic-policy episode: its soft return's two parts and the critic's fit along it."""
    gamma, scale, alpha, per_agent = _objective(cfg)
    expert = controllers.scripted(env.params)
    obs, info = env.reset(seed=env_seed)
    rewards, entropies, predicted, pulls = [], [], [], []
    while True:
        with torch.no_grad():
            observed = torch.from_numpy(obs)[None]
            action, log_prob = agent.actor.sample(observed)
            predicted.append(agent.read(agent.q(observed, action))[0].numpy())
        pulls.append(_pull_to_scripted(agent, observed, action, expert(obs)))
        obs, reward, terminated, truncated, info = env.step(action[0].numpy())
        rewards.append(scale * _rewards(reward, info, len(obs), per_agent))
        entropies.append(-alpha * log_prob[0].numpy())
        if terminated or truncated:
            break
    rewards, entropies, predicted = np.array(rewards), np.array(entropies), np.array(predicted)
    discount = gamma ** np.arange(len(rewards))[:, None]
    realised = _discounted_tail(rewards + entropies, gamma) - entropies  # Q's target: a_t's own entropy left out
    return {
        "outcome": info["outcome"],
        "steps": len(rewards),
        "reward_part": float((discount * rewards).sum(axis=0).mean()),
        "entropy_part": float((discount * entropies).sum(axis=0).mean()),
        "q_predicted": float(predicted.mean()),
        "q_realised": float(realised.mean()),
        "predicted": predicted.ravel(),
        "realised": realised.ravel(),
        "grad_to_scripted": float(np.mean(pulls)),
    }


def _pull_to_scripted(agent: SAC, observed: torch.Tensor, action: torch.Tensor, scripted: np.ndarray) -> np.ndarray:
    """Per agent, the cosine between the actor loss's critic gradient at ``action`` (1, N, act) and the step from
    ``action`` to the scripted controller's action there (0 where either is zero)."""
    drawn = action.detach().requires_grad_(True)
    q = agent.read(agent.policy_q(observed, drawn))
    (gradient,) = torch.autograd.grad(q.sum(), drawn)
    toward = torch.from_numpy(scripted)[None] - drawn.detach()
    return torch.nn.functional.cosine_similarity(gradient, toward, dim=-1)[0].numpy()


def demonstrated_episode(env: MultiUAVEnv, env_seed: int, cfg: Mapping, rng: np.random.Generator) -> dict:
    """One episode of the scripted controller flown with the training's pulse and noise: its reward part."""
    gamma, scale, _, per_agent = _objective(cfg)
    expert = controllers.scripted(env.params)
    bias = np.asarray(cfg["exploration"]["action_bias"], dtype=np.float32)
    rewards, info = [], {}
    for step in scripted_episode(env, expert, env_seed, rng, cfg["exploration"], bias):
        rewards.append(scale * _rewards(step.reward, step.info, len(step.obs), per_agent))
        info = step.info
    rewards = np.array(rewards)
    discount = gamma ** np.arange(len(rewards))[:, None]
    nan = float("nan")
    return {
        "outcome": info["outcome"],
        "steps": len(rewards),
        "reward_part": float((discount * rewards).sum(axis=0).mean()),
        "entropy_part": nan,
        "q_predicted": nan,
        "q_realised": nan,
        "predicted": np.array([]),
        "realised": np.array([]),
        "grad_to_scripted": nan,
    }


def summarise(policy: str, episodes: pd.DataFrame) -> pd.DataFrame:
    """Means per outcome and over every episode ('all'), one row each."""
    groups = [("all", episodes), *sorted(episodes.groupby("outcome"), key=lambda g: g[0])]
    rows = []
    for outcome, part in groups:
        means = part[["steps", "reward_part", "entropy_part", "q_predicted", "q_realised", "grad_to_scripted"]].mean()
        predicted, realised = np.concatenate(part["predicted"].tolist()), np.concatenate(part["realised"].tolist())
        rows.append(
            {
                "policy": policy,
                "outcome": outcome,
                "episodes": len(part),
                **means.to_dict(),
                "soft_return": means["reward_part"] + means["entropy_part"],
                "q_bias": means["q_predicted"] - means["q_realised"],
                "q_corr": float(np.corrcoef(predicted, realised)[0, 1]) if len(predicted) > 2 else float("nan"),
            }
        )
    return pd.DataFrame(rows, columns=COLUMNS)


def measure(
    policies: Mapping[str, tuple[SAC, Mapping]], seeds: list[int], demonstrated: Mapping | None
) -> pd.DataFrame:
    """The table of every named (agent, its run config) and, with ``demonstrated`` (a run config), the scripted
    controller flown as the demonstrations are; each in its own training env on ``seeds``."""
    tables = []
    for name, (agent, cfg) in policies.items():
        torch.manual_seed(derive_seed(0, PURPOSE))
        env = MultiUAVEnv(config=cfg["env"])
        tables.append(summarise(name, pd.DataFrame([policy_episode(agent, env, s, cfg) for s in seeds])))
    if demonstrated is not None:
        rng = np.random.default_rng(derive_seed(0, PURPOSE))
        env = MultiUAVEnv(config=demonstrated["env"])
        rows = [demonstrated_episode(env, s, demonstrated, rng) for s in seeds]
        tables.append(summarise("demonstrated (scripted with the training noise)", pd.DataFrame(rows)))
    return pd.concat(tables, ignore_index=True)
