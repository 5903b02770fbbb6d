"""A run's schedule: when to explore, update, evaluate and checkpoint, read from the config's ``sac``,
``exploration`` and ``train`` sections; each field's default (the paper's value) has its one home here."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

from replication.errors import ConfigError


@dataclasses.dataclass(frozen=True)
class Schedule:
    """When to explore, update, evaluate and checkpoint (config ``sac``, ``exploration``, ``train``)."""

    episodes: int
    warmup_steps: int
    update_every: int
    critic_updates: int
    actor_updates: int
    pulse_prob: float
    noise_std: float
    noise_placement: str  # "after_tanh" (added to the squashed action) or "before_tanh" (to the Gaussian sample)
    action_bias: tuple[float, ...]
    eval_every: int
    eval_episodes: int
    checkpoint_every: int
    demonstrations: int = 0  # scripted episodes in the replay before training (a departure; the paper's: none)
    demonstration_pulse_prob: float | None = None  # their pulse probability (None: the training's, pulse_prob)
    counterfactual_actions: int = 0  # one-step transitions per flown step with one UAV's action redrawn, not flown
    counterfactual_horizon: int = 1  # steps each such branch lasts, flown on by the training's policy after the first
    crash_window_branches: int = 0  # after an obstacle crash: its window's candidate actions flown on, this many times

    @classmethod
    def from_config(cls, cfg: Mapping) -> Schedule:
        """The schedule of ``cfg``; ConfigError for a counterfactual horizon without the counterfactuals it shapes."""
        sac, exploration, train = cfg["sac"], cfg["exploration"], cfg["train"]
        horizon = train.get("counterfactual_horizon", cls.counterfactual_horizon)
        if horizon != cls.counterfactual_horizon and not train.get("counterfactual_actions"):
            raise ConfigError(
                f"train.counterfactual_horizon: got {horizon} without train.counterfactual_actions; expected 1, or "
                "counterfactual_actions > 0 (the branches it lengthens)"
            )
        return cls(
            episodes=sac["episodes"],
            warmup_steps=sac["warmup_steps"],
            update_every=sac["update_every"],
            critic_updates=sac["critic_updates"],
            actor_updates=sac["actor_updates"],
            pulse_prob=exploration["pulse_prob"],
            noise_std=exploration["noise_std"],
            noise_placement=exploration["noise_placement"],
            action_bias=tuple(exploration["action_bias"]),
            eval_every=train["eval_every"],
            eval_episodes=train["eval_episodes"],
            checkpoint_every=train["checkpoint_every"],
            demonstrations=train.get("demonstrations", cls.demonstrations),
            demonstration_pulse_prob=train.get("demonstration_pulse_prob", cls.demonstration_pulse_prob),
            counterfactual_actions=train.get("counterfactual_actions", cls.counterfactual_actions),
            counterfactual_horizon=train.get("counterfactual_horizon", cls.counterfactual_horizon),
            crash_window_branches=train.get("crash_window_branches", cls.crash_window_branches),
        )
