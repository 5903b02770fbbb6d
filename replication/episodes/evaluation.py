"""Held-out evaluation of any policy, learned or hand-written, on the same env seeds.

``reference_env_seeds`` are 200 env seeds of their own purpose, used by no training episode and no periodic
evaluation; with the fixed seeds of ``eval.csv`` they form the *held-out set* on which the final trained
policies (``final_eval.csv``) and the reference controllers (``reference.csv``) are compared.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np
import pandas as pd
import torch

from replication.contracts import COLLISIONS, FINAL_EVAL_COLUMNS, REFERENCE_COLUMNS
from replication.learn.sac import SAC
from replication.learn.seeding import derive_seed
from replication.learn.train import eval_env_seeds
from replication.spec import judged
from replication.world import controllers
from replication.world.env import MultiUAVEnv

REFERENCE_PURPOSE = "reference"
REFERENCE_EPISODES = 200

Policy = Callable[[np.ndarray], np.ndarray]


def reference_env_seeds(count: int = REFERENCE_EPISODES) -> list[int]:
    """Held-out env seeds of their own purpose: the same for every run and every controller."""
    return [derive_seed(0, REFERENCE_PURPOSE, k) for k in range(count)]


def held_out_seeds(eval_episodes: int) -> list[int]:
    """The fixed seeds of eval.csv followed by the 200 reference seeds."""
    return eval_env_seeds(eval_episodes) + reference_env_seeds()


def episode(policy: Policy, env: MultiUAVEnv, env_seed: int) -> dict:
    """One episode of ``policy`` from ``env.reset(seed=env_seed)``: outcome, return, steps, wall share."""
    obs, info = env.reset(seed=env_seed)
    total, steps, at_wall = 0.0, 0, 0
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        total += float(reward)
        steps += 1
        at_wall += int(np.count_nonzero(info["wall_contact"]))
        if terminated or truncated:
            wall_share = at_wall / (steps * env.params.n_uavs)
            return {
                "env_seed": env_seed,
                "outcome": info["outcome"],
                "return": total,
                "steps": steps,
                "wall_share": wall_share,
            }


def evaluate(policy: Policy, env: MultiUAVEnv, seeds: list[int]) -> pd.DataFrame:
    """One row per held-out episode."""
    return pd.DataFrame([episode(policy, env, s) for s in seeds])


def trained_policy(agent: SAC) -> Policy:
    """The deterministic policy tanh(mean) of a trained agent, as a numpy callable."""
    return lambda obs: agent.act(torch.from_numpy(obs), deterministic=True).numpy()


def final_eval(policy: Policy, cfg: Mapping, variant: str, seed: int) -> pd.DataFrame:
    """final_eval.csv of a run (ours, a peer's or the imitation's): its final policy on the held-out set."""
    env = MultiUAVEnv(config=judged(cfg["env"]))
    rows = evaluate(policy, env, held_out_seeds(cfg["train"]["eval_episodes"]))
    return rows.assign(variant=variant, seed=seed)[FINAL_EVAL_COLUMNS]


def reference_controllers(cfg: Mapping) -> dict[str, Policy]:
    """The three reference controllers for the env of ``cfg``; ``random`` draws from its own seeded stream."""
    params = MultiUAVEnv(config=judged(cfg["env"])).params
    rng = np.random.default_rng(derive_seed(0, REFERENCE_PURPOSE))
    return {
        "random": controllers.random(params, cfg["exploration"]["action_bias"], rng),
        "straight": controllers.straight(params),
        "scripted": controllers.scripted(params),
    }


def summarise(policy: str, rows: pd.DataFrame) -> dict:
    """One row of reference.csv from the held-out episodes of one policy."""
    return {
        "policy": policy,
        "episodes": len(rows),
        "success_rate": float((rows["outcome"] == "success").mean()),
        "collision_rate": float(rows["outcome"].isin(COLLISIONS).mean()),
        "timeout_rate": float((rows["outcome"] == "timeout").mean()),
        "mean_return": float(rows["return"].mean()),
        "mean_steps": float(rows["steps"].mean()),
    }


def reference_table(cfg: Mapping) -> pd.DataFrame:
    """reference.csv: every reference controller on the held-out set of ``cfg``."""
    env = MultiUAVEnv(config=judged(cfg["env"]))
    seeds = held_out_seeds(cfg["train"]["eval_episodes"])
    rows = [summarise(name, evaluate(policy, env, seeds)) for name, policy in reference_controllers(cfg).items()]
    return pd.DataFrame(rows, columns=REFERENCE_COLUMNS)


def with_imitation(table: pd.DataFrame, imitation_rows: pd.DataFrame) -> pd.DataFrame:
    """reference.csv with the imitation reference's row (from its final_eval.csv) after scripted's."""
    row = pd.DataFrame([summarise("imitation", imitation_rows)], columns=REFERENCE_COLUMNS)
    return pd.concat([table, row], ignore_index=True)
