"""stable-baselines3's SAC on the project's env, centralised: the peer a reader would run instead of our SAC.

One policy sees the concatenated observation rows of every UAV (exactly the rows our actor sees, nothing more)
and emits the joint action; it learns from the team reward times ``sac.reward_scale``. The paper's §4.1 values
map one to one where SB3 has an argument for them (:func:`sb3_arguments`); SB3's defaults stand for the rest, its
own exploration included (no pulse, speed bias or added noise), and being centralised it has one reward, the
team's, whatever ``sac.reward_assignment`` says. A learner knob of ours that SB3 has no argument for (n-step
returns, normalised critics, the demonstrations and their terms, ...) is refused where it is off its default.
Training episodes use the same env seeds as our runs; the budget is a number of env steps, that of our baseline
runs of the same configuration, so the two are compared per sample. Outputs follow our run-file contracts where
they apply: ``final_eval.csv`` on the held-out set and ``provenance.json``.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Mapping
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch
from gymnasium import spaces

from replication.config import config_hash
from replication.contracts import FINAL_EVAL_FILE
from replication.episodes import evaluation
from replication.errors import ConfigError
from replication.learn.sac import AUTO_ALPHA, INITIAL_ALPHA, SACParams
from replication.learn.schedule import Schedule
from replication.learn.seeding import derive_seed
from replication.outputs import write_text
from replication.provenance import machine_provenance, write_provenance
from replication.world.env import MultiUAVEnv

ENTROPY = {  # learner (contracts.PEER_LEARNERS) -> its entropy coefficient: the paper's fixed alpha, or SB3's tuning
    "sb3_sac": "paper",
    "sb3_sac_auto": "auto",
}


class Centralised(gym.Wrapper):
    """The N-agent env as one agent: observation (N * obs_dim,), action (N * act_dim,), reward scaled.

    Every reset draws the layout of training episode k from ``derive_seed(seed, "env", k)``, as our runs do, and
    ignores the seed its caller passes (SB3 passes one at the first reset only).
    """

    def __init__(self, env: gym.Env, reward_scale: float, seed: int):
        super().__init__(env)
        self.n_agents, obs_dim = env.observation_space.shape
        self.act_dim = env.action_space.shape[1]
        box = env.observation_space
        self.observation_space = spaces.Box(box.low.reshape(-1), box.high.reshape(-1), dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(self.n_agents * self.act_dim,), dtype=np.float32)
        self.reward_scale, self.seed, self.episodes = reward_scale, seed, 0

    def reset(self, *, seed=None, options=None):
        obs, info = self.env.reset(seed=derive_seed(self.seed, "env", self.episodes), options=options)
        self.episodes += 1
        return obs.reshape(-1), info

    def step(self, action):
        joint = np.asarray(action, dtype=np.float32).reshape(self.n_agents, self.act_dim)
        obs, reward, terminated, truncated, info = self.env.step(joint)
        return obs.reshape(-1), self.reward_scale * float(reward), terminated, truncated, info


# Our learner's knobs that SB3's SAC has no argument for, by config key: at their defaults (the dataclass fields,
# their one home) the two learners agree; off them the peer would silently train something else.
UNEXPRESSED = {
    **{
        f"sac.{name}": (SACParams, name)
        for name in (
            "n_step",
            "critic_layer_norm",
            "actor_gradient",
            "demonstration_bc",
            "demonstration_bc_until",
            "demonstration_bc_from",
            "demonstration_bc_q_filter",
            "demonstration_share",
            "mc_return_bound",
            "demonstration_conservative",
            "critic_free_actor",
            "critic_input",
            "critic_terminal_share",
            "collision_critic",
            "completion_critic",
            "critic_mirror",
            "critic_weight_decay",
            "critic_value_bins",
            "critic_value_min",
            "critic_value_max",
            "critic_ensemble",
            "critic_dropout",
            "critic_hidden_sizes",
            "actor_candidates",
            "actor_candidate_weight",
        )
    },
    "train.demonstrations": (Schedule, "demonstrations"),
    "train.demonstration_pulse_prob": (Schedule, "demonstration_pulse_prob"),
    "train.counterfactual_actions": (Schedule, "counterfactual_actions"),
    "train.counterfactual_horizon": (Schedule, "counterfactual_horizon"),
    "train.crash_window_branches": (Schedule, "crash_window_branches"),
}


def _default(owner, name: str):
    return next(f.default for f in dataclasses.fields(owner) if f.name == name)


def unexpressed_knobs(cfg: Mapping) -> dict[str, tuple]:
    """{key: (value, default)} of every learner knob of ``cfg`` that SB3 cannot express and that is off its default."""
    found = {}
    for key, (owner, name) in UNEXPRESSED.items():
        section, _, field = key.partition(".")
        value, default = cfg.get(section, {}).get(field, _default(owner, name)), _default(owner, name)
        if value != default:
            found[key] = (value, default)
    return found


def sb3_arguments(cfg: Mapping, learner: str) -> dict:
    """SB3 ``SAC`` keyword arguments from the config's ``sac`` section: each a value SB3 has one argument for."""
    if learner not in ENTROPY:
        raise ConfigError(f"learner: got {learner!r}, expected one of {', '.join(ENTROPY)}")
    unexpressed = unexpressed_knobs(cfg)
    if unexpressed:
        got = ", ".join(f"{k} = {v!r}" for k, (v, _) in unexpressed.items())
        expected = ", ".join(f"{d!r}" for _, d in unexpressed.values())
        raise ConfigError(
            f"{got}: stable-baselines3's SAC has no argument for {'these' if len(unexpressed) > 1 else 'this'}, "
            f"expected the default ({expected}) for a peer run"
        )
    sac = cfg["sac"]
    for a, b in (("actor_lr", "critic_lr"), ("actor_updates", "critic_updates")):
        if sac[a] != sac[b]:
            raise ConfigError(
                f"sac.{a} / sac.{b}: got {sac[a]!r} and {sac[b]!r}, expected equal values (SB3 has one for both)"
            )
    return {
        "learning_rate": sac["actor_lr"],
        "batch_size": sac["batch_size"],
        "gamma": sac["gamma"],
        "tau": sac["tau"],
        "buffer_size": sac["buffer_size"],
        "learning_starts": sac["warmup_steps"],
        "train_freq": sac["update_every"],
        "gradient_steps": sac["critic_updates"],
        "ent_coef": _paper_entropy(sac["alpha"]) if ENTROPY[learner] == "paper" else "auto",
        "policy_kwargs": {"net_arch": list(sac["hidden_sizes"])},
    }


def _paper_entropy(alpha) -> float | str:
    """SB3's ``ent_coef`` for the configuration's alpha: the number, or a learned one from the same start."""
    return f"auto_{INITIAL_ALPHA}" if alpha == AUTO_ALPHA else alpha


def run(cfg: Mapping, learner: str, seed: int, env_steps: int, out_dir: str | Path) -> dict:
    """Train one peer run for ``env_steps`` env steps, evaluate it on the held-out set, write its run files."""
    from stable_baselines3 import SAC

    arguments = sb3_arguments(cfg, learner)  # refuses a config SB3 cannot express before any work
    torch.set_num_threads(1)
    env = Centralised(MultiUAVEnv(config=cfg["env"]), cfg["sac"]["reward_scale"], seed)
    model = SAC("MlpPolicy", env, seed=derive_seed(seed, "sb3"), device="cpu", **arguments)
    started = time.perf_counter()
    model.learn(total_timesteps=env_steps, progress_bar=False)
    wall = time.perf_counter() - started
    n_agents, act_dim = env.n_agents, env.act_dim

    def policy(obs: np.ndarray) -> np.ndarray:
        return model.predict(obs.reshape(-1), deterministic=True)[0].reshape(n_agents, act_dim)

    rows = evaluation.final_eval(policy, cfg, learner, seed)
    out_dir = Path(out_dir)
    write_text(out_dir / FINAL_EVAL_FILE, rows.to_csv(index=False))
    provenance = {
        "variant": learner,
        "seed": seed,
        "config_hash": config_hash(cfg),
        "sb3_arguments": arguments,
        "wall_seconds": round(wall, 3),
        "episodes": env.episodes,
        "env_steps": int(model.num_timesteps),
        "update_rounds": int(model._n_updates),
        **machine_provenance(("stable_baselines3",)),
    }
    write_provenance(out_dir, provenance)
    return provenance
