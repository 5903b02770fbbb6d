"""One seeded training run (Algorithm 1): episodes, evaluations, checkpoints and the run's output files.

Outputs in ``out_dir``: ``episodes.csv`` (one row per training episode), ``eval.csv`` (one row per
evaluation on the fixed held-out env seeds), ``model.pt`` and ``provenance.json``; all written
atomically at the end. The CSVs hold no wall-clock values, so identical runs give identical bytes.
A checkpoint every ``checkpoint_every`` episodes holds everything needed to resume byte-identically.

It stays one module past 350 lines: the Trainer owns every piece of a run's state (replay, demonstrations, rng,
counters) that its checkpoint must capture; what touches none of it lives in ``schedule``, ``exploration``,
``checkpoint`` and ``replication.provenance``.
"""

from __future__ import annotations

import functools
import json
import math
import os
import sys
import time
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path

import gymnasium as gym
import numpy as np
import pandas as pd
import torch
from tqdm import tqdm

from replication.config import config_hash
from replication.contracts import (
    CRASH_WINDOW_STEPS,
    DIAGNOSTICS_FILE,
    EPISODE_COLUMNS,
    EPISODES_FILE,
    EVAL_COLUMNS,
    EVAL_FILE,
    MODEL_FILE,
    ROUND_GFLOP_FIELD,
)
from replication.errors import ConfigError, NonFiniteLoss
from replication.learn import checkpoint as checkpoint_file
from replication.learn.counterfactual import (
    CRASH_WINDOW_GRID,
    TO_THE_END,
    branch,
    candidate_actions,
    counterfactual_steps,
)
from replication.learn.critic_step import critic_step, demonstration_batch, sample_batch
from replication.learn.exploration import ScriptedStep, scripted_episode, uniform_action, with_training_noise
from replication.learn.imitation import Demonstrations
from replication.learn.model import save_model
from replication.learn.replay import NStepWindow, ReplayBuffer, realised_returns
from replication.learn.sac import SAC, SACParams
from replication.learn.schedule import Schedule
from replication.learn.seeding import derive_seed
from replication.outputs import write_text
from replication.provenance import machine_provenance, write_provenance
from replication.spec import judged
from replication.world import controllers, symmetry
from replication.world.env import MultiUAVEnv

EVAL_PURPOSE = "eval"  # evaluation env seeds depend on this purpose only: the same for every run
DEMONSTRATION_PURPOSE = "demonstrations"  # layouts and noise of the scripted episodes seeded into the replay


def critic_design_inputs(env: gym.Env) -> dict:
    """What the critic designs take from the world (``SAC``'s keywords): what a UAV's collision and its reaching the
    target add to its r_i, and the world's mirror symmetries; nothing for an env that is not the UAV world."""
    world = env.unwrapped
    if not isinstance(world, MultiUAVEnv):
        return {}
    r = world.params.reward
    rewards = {"collision": -r.collision_penalty / r.divisor, "completion": r.completion_bonus / r.divisor}
    return {"event_rewards": rewards, "mirrors": symmetry.mirrors(world.params)}


def agent_events(info: Mapping) -> dict[str, np.ndarray]:
    """Which UAVs collided and which reached the target in a step (the event critics' flags), from the env's info."""
    events = {"collided": info["collided"]} if "collided" in info else {}
    if "reward_terms" in info:
        events["reached"] = info["reward_terms"]["completion"] > 0
    return events


def eval_env_seeds(count: int) -> list[int]:
    """The fixed, held-out env seeds of every evaluation (never used for a training episode)."""
    return [derive_seed(0, EVAL_PURPOSE, k) for k in range(count)]


def uav_env_factory(cfg: Mapping, judging: bool = False) -> Callable[[], gym.Env]:
    """The paper's environment built from the config ``env`` section; ``judging``: under the paper's episode rules."""
    env_cfg = judged(cfg["env"]) if judging else cfg["env"]
    return lambda: MultiUAVEnv(config=env_cfg)


def _outcome(info: Mapping, terminated: bool, truncated: bool) -> str:
    """The env's own outcome label, or a generic one for envs that give none."""
    return info.get("outcome") or ("timeout" if truncated and not terminated else "terminated")


def _mean_or_nan(values: list[float]) -> float:
    return float(np.mean(values)) if values else math.nan


def demonstration_steps(cfg: Mapping, schedule: Schedule, seed: int, env) -> Iterator[ScriptedStep]:
    """The ``train.demonstrations`` scripted episodes a run of ``seed`` seeds its replay with, step by step: the
    scripted controller flown with the training's pulse and noise (or ``train.demonstration_pulse_prob``'s pulses),
    each on its own layout (what ``Trainer.seed_replay`` stores, and the critic bench fits beside its data)."""
    expert = controllers.scripted(env.params)
    bias = np.asarray(cfg["exploration"]["action_bias"], dtype=np.float32)
    rng = np.random.default_rng(derive_seed(seed, DEMONSTRATION_PURPOSE))
    exploration = cfg["exploration"]
    if schedule.demonstration_pulse_prob is not None:
        exploration = {**exploration, "pulse_prob": schedule.demonstration_pulse_prob}
    for k in range(schedule.demonstrations):
        yield from scripted_episode(env, expert, derive_seed(seed, DEMONSTRATION_PURPOSE, k), rng, exploration, bias)


class Trainer:
    """Runs Algorithm 1 for one (variant, seed) and owns all of that run's state."""

    def __init__(self, cfg: Mapping, variant: str, seed: int, env_factory: Callable[[], gym.Env] | None = None):
        self.cfg, self.variant, self.seed = cfg, variant, int(seed)
        self.env_factory = env_factory
        self.hash = config_hash(cfg)
        self.schedule = Schedule.from_config(cfg)
        self.env = (env_factory or uav_env_factory(cfg))()
        self.eval_env = (env_factory or uav_env_factory(cfg, judging=True))()
        n, obs_dim = self.env.observation_space.shape
        self.n_agents, self.act_dim = n, self.env.action_space.shape[1]
        if len(self.schedule.action_bias) != self.act_dim:
            raise ConfigError(
                f"exploration.action_bias: got {list(self.schedule.action_bias)} "
                f"(length {len(self.schedule.action_bias)}), expected length {self.act_dim} (the action size)"
            )
        torch.manual_seed(derive_seed(seed, "torch"))
        params = SACParams.from_config(cfg["sac"])
        self.agent = SAC(variant, n, obs_dim, self.act_dim, params, **critic_design_inputs(self.env))
        self.per_agent_reward = cfg["sac"]["reward_assignment"] == "per_agent"
        self.buffer = self._replay(cfg["sac"]["buffer_size"])
        n_step = self.agent.params.n_step
        self.n_step = NStepWindow(n_step, self.agent.params.gamma) if n_step > 1 else None
        # With sac.demonstration_share: the demonstrations' transitions, kept apart from the online replay.
        self.demonstration_buffer = (
            self._replay(self.schedule.demonstrations * cfg["env"]["max_steps"])
            if self.agent.params.demonstration_share
            else None
        )
        self.rng = np.random.default_rng(derive_seed(seed, "exploration"))
        self.episode = 0  # episodes completed
        self.env_steps = 0
        self.updates = 0
        self.since_update = 0
        self.episode_rows: list[dict] = []
        self.eval_rows: list[dict] = []
        self.diagnostic_rows: list[dict] = []
        self.wall_seconds = 0.0
        self.resumed_from: int | None = None
        self.demonstration_steps = 0
        # With sac.demonstration_bc (or _conservative): the seeded episodes' observations and scripted clean actions.
        self.demonstrations: Demonstrations | None = None
        # With train.counterfactual_actions or crash_window_branches: a second training env, replayed to each flown
        # state a branch starts from (counterfactual.py).
        self.counterfactual_env = self._counterfactual_env()
        # With sac.mc_return_bound: the current episode's step rewards and its transitions' slots, until it ends.
        self.episode_rewards: list = []
        self.episode_slots: list[int] = []

    def _counterfactual_env(self) -> gym.Env | None:
        """The env counterfactual steps and crash-window branches are taken in, or None without them; refused beside
        the knobs that store a transition by its episode (n-step windows, the realised-return bound), which a step not
        flown has not."""
        s, p = self.schedule, self.agent.params
        knob = next((k for k in ("counterfactual_actions", "crash_window_branches") if getattr(s, k)), None)
        if knob is None:
            return None
        if p.n_step > 1 or p.mc_return_bound:
            raise ConfigError(
                f"train.{knob}: got {getattr(s, knob)} beside sac.n_step {p.n_step} and sac.mc_return_bound "
                f"{p.mc_return_bound}; expected n_step 1 and no bound with it"
            )
        return (self.env_factory or uav_env_factory(self.cfg))()

    def _replay(self, capacity: int) -> ReplayBuffer:
        """A replay buffer holding what this run's learner knobs read (n-step discounts, returns, collisions)."""
        p = self.agent.params
        n, obs_dim = self.env.observation_space.shape
        return ReplayBuffer(
            capacity,
            n,
            obs_dim,
            self.act_dim,
            self.per_agent_reward,
            with_discount=p.n_step > 1,
            with_return_bound=p.mc_return_bound,
            with_collided=p.collision_critic != "none",
            with_reached=p.completion_critic != "none",
        )

    # ------------------------------------------------------------------ acting
    def _train_action(self, obs: np.ndarray) -> np.ndarray:
        bias = np.asarray(self.schedule.action_bias)
        if self.env_steps < self.schedule.warmup_steps:
            action = uniform_action(self.rng, (self.n_agents, self.act_dim), bias)
            return np.clip(action, -1.0, 1.0).astype(np.float32)
        before_tanh = self.schedule.noise_placement == "before_tanh"
        act = self.agent.act_before_squash if before_tanh else self.agent.act
        sample = act(torch.from_numpy(obs)).numpy()
        return with_training_noise(sample, self.rng, self.cfg["exploration"], bias, squash=before_tanh)

    def _store_counterfactuals(self, env_seed: int, flown: list, obs: np.ndarray, action: np.ndarray) -> None:
        """``train.counterfactual_actions`` branches from ``obs`` with one UAV's action redrawn, into the replay beside
        the flown step (``counterfactual``): ``train.counterfactual_horizon`` steps each at most, after the first flown
        on as training flies (``_train_action``); never flown, and no env step counted."""
        s = self.schedule
        steps = counterfactual_steps(
            self.counterfactual_env,
            env_seed,
            flown,
            obs,
            action,
            self.rng,
            s.counterfactual_actions,
            s.counterfactual_horizon,
            self._train_action,
        )
        self._store_not_flown(steps)

    def _store_crash_window_branches(self, env_seed: int, flown: list, visited: list, crashed: np.ndarray) -> None:
        """``train.crash_window_branches`` C, after an obstacle crash: from each of the last ``CRASH_WINDOW_STEPS``
        flown states, every candidate of each crashing UAV's own action (``candidate_actions``: the flown one, then a
        ``CRASH_WINDOW_GRID`` grid, the others' as flown) flown on as training flies to the episode's end, C times,
        every step into the replay (``counterfactual.branch``); never flown, and no env step counted."""
        copies = self.schedule.crash_window_branches
        for t in range(max(0, len(flown) - CRASH_WINDOW_STEPS), len(flown)):
            for uav in crashed:
                for first in np.tile(candidate_actions(flown[t], uav, CRASH_WINDOW_GRID), (copies, 1, 1)):
                    steps = branch(
                        self.counterfactual_env, env_seed, flown[:t], visited[t], first, TO_THE_END, self._train_action
                    )
                    self._store_not_flown(steps)

    def _store_not_flown(self, steps) -> None:
        """Each step of a counterfactual branch (``counterfactual.Counterfactual``) into the replay as its own one-step
        transition."""
        for step in steps:
            stored = self._stored_reward(step.reward, step.info)
            events = agent_events(step.info)
            self._store(step.obs, step.action, stored, step.next_obs, step.terminated, True, events=events)

    # ------------------------------------------------------------------ learning
    def _update_round(self, losses: dict[str, list[float]]) -> None:
        s = self.schedule
        conservative = self.agent.params.demonstration_conservative
        for _ in range(s.critic_updates):
            critic_loss, entropy, q_mean = critic_step(
                self.agent,
                self.buffer,
                self.rng,
                self.demonstration_buffer,
                self._demonstration_batch if conservative else None,
            )
            self._guard("critic", critic_loss)
            losses["critic"].append(critic_loss)
            losses["q"].append(q_mean)
            if entropy is not None:
                losses["entropy"].append(entropy)
            if self.agent.params.mc_return_bound:
                losses["bound"].append(self.agent.bound_share)
            if conservative:
                losses["gap"].append(self.agent.demonstration_gap)
        for _ in range(s.actor_updates):
            obs = sample_batch(self.agent.params, self.buffer, self.rng, self.demonstration_buffer)["obs"]
            bc_weight = self.agent.bc_weight(self.episode)
            demonstration = self._demonstration_batch() if bc_weight else None
            actor_loss, log_prob = self.agent.update_actor(obs, demonstration, bc_weight)
            if demonstration is not None and self.agent.params.demonstration_bc_q_filter:
                losses["cloned"].append(self.agent.cloned_share)
            if self.agent.pulls_candidates:
                losses["candidate"].append(self.agent.candidate_share)
            self._guard("actor", actor_loss)
            losses["actor"].append(actor_loss)
            losses["log_prob"].append(log_prob)
        self.agent.update_target()
        self.updates += 1

    def _demonstration_batch(self) -> tuple[torch.Tensor, torch.Tensor] | None:
        """A uniform batch of (observations, scripted clean actions) for the BC term or the conservative gap; None
        without demonstrations."""
        if self.demonstrations is None:
            return None
        return demonstration_batch(self.demonstrations, self.rng, self.agent.params.batch_size)

    def _guard(self, which: str, loss: float) -> None:
        if not math.isfinite(loss):
            raise NonFiniteLoss(
                f"non-finite {which} loss ({loss}) in episode {self.episode + 1}, update round {self.updates + 1}; "
                "the last good checkpoint is kept"
            )

    def _ready_to_update(self) -> bool:
        s = self.schedule
        return (
            self.env_steps >= s.warmup_steps
            and self.since_update >= s.update_every
            and self.buffer.size >= self.agent.params.batch_size
        )

    # ------------------------------------------------------------------ episodes
    def run_episode(self) -> dict:
        """One training episode; returns its row of episodes.csv (its diagnostics row goes to diagnostic_rows)."""
        env_seed = derive_seed(self.seed, "env", self.episode)
        obs, info = self.env.reset(seed=env_seed)
        kinds = ("critic", "actor", "entropy", "q", "log_prob", "cloned", "bound", "gap", "candidate")
        losses: dict[str, list[float]] = {k: [] for k in kinds}
        total, steps, actions, visited, at_wall = 0.0, 0, [], [], []
        while True:
            action = self._train_action(obs)
            if self.schedule.counterfactual_actions:
                self._store_counterfactuals(env_seed, actions, obs, action)
            visited.append(obs)
            next_obs, reward, terminated, truncated, info = self.env.step(action)
            stored, over = self._stored_reward(reward, info), terminated or truncated
            self._store(obs, action, stored, next_obs, terminated, over, events=agent_events(info))
            obs = next_obs
            total += float(reward)
            steps += 1
            actions.append(action)
            at_wall.append(info.get("wall_contact", math.nan))
            self.env_steps += 1
            self.since_update += 1
            if self._ready_to_update():
                self._update_round(losses)
                self.since_update = 0
            if terminated or truncated:
                break
        outcome = _outcome(info, terminated, truncated)
        if self.schedule.crash_window_branches and outcome == "collision_obstacle":
            self._store_crash_window_branches(env_seed, actions, visited, np.flatnonzero(info["collided"]))
        self.episode += 1
        self.diagnostic_rows.append(self._diagnostics(losses, np.asarray(actions), np.asarray(at_wall)))
        return {
            "variant": self.variant,
            "seed": self.seed,
            "episode": self.episode,
            "return": total,
            "steps": steps,
            "outcome": outcome,
            "success": int(outcome == "success"),
            "env_steps_total": self.env_steps,
            "coverage": float(info.get("coverage", math.nan)),
            "critic_loss": _mean_or_nan(losses["critic"]),
            "actor_loss": _mean_or_nan(losses["actor"]),
            "attention_entropy": _mean_or_nan(losses["entropy"]),
        }

    def seed_replay(self) -> None:
        """``train.demonstrations`` episodes of the scripted controller, flown with the training's pulse and noise
        (or ``train.demonstration_pulse_prob``'s pulses) on their own layouts, stored as transitions (the action
        flown, the env's reward) before training starts: in the replay, or with ``sac.demonstration_share`` in the
        demonstrations' own buffer.

        The noise is added to the controller's action whatever ``exploration.noise_placement`` says: the
        controller has no Gaussian sample before a tanh, and its turns sit at +-1, where atanh is infinite, so
        "before the tanh" has no meaning for it (the imitation reference flies it the same way).
        With ``sac.demonstration_bc`` (or ``sac.demonstration_conservative``) each visited observation is also kept
        with the controller's clean action there (the label, as the imitation reference's), for the actor's
        behaviour-cloning term (or the critic's conservative gap)."""
        env = (self.env_factory or uav_env_factory(self.cfg))()
        seen, labels = [], []
        for step in demonstration_steps(self.cfg, self.schedule, self.seed, env):
            seen.append(step.obs)
            labels.append(step.label)
            over = step.terminated or step.truncated
            reward = self._stored_reward(step.reward, step.info)
            self._store(
                step.obs,
                step.action,
                reward,
                step.next_obs,
                step.terminated,
                over,
                self.demonstration_buffer,
                agent_events(step.info),
            )
            self.demonstration_steps += 1
        if self.agent.params.demonstration_bc or self.agent.params.demonstration_conservative:
            self.demonstrations = Demonstrations(np.stack(seen), np.stack(labels), self.schedule.demonstrations)

    def _store(
        self, obs, action, reward, next_obs, terminated: bool, episode_over: bool, into=None, events=None
    ) -> None:
        """Into the replay (or ``into``): this step's transition, or the n-step ones it completes (``sac.n_step``);
        with ``sac.mc_return_bound``, at the episode's end, each of its transitions' realised return; with the event
        critics, which agents had each event (``events``: ``agent_events``)."""
        buffer = self.buffer if into is None else into
        if self.n_step is None:
            slots = [buffer.add(obs, action, reward, next_obs, terminated, **(events or {}))]
        else:
            transitions = self.n_step.push(obs, action, reward, next_obs, terminated, episode_over)
            slots = [buffer.add(*transition) for transition in transitions]
        if not self.agent.params.mc_return_bound:
            return
        # n-step transitions come out in step order, one per step, so slot k holds the one that starts at step k.
        self.episode_rewards.append(reward)
        self.episode_slots.extend(slots)
        if episode_over:
            p = self.agent.params
            returns = realised_returns(np.asarray(self.episode_rewards), p.gamma, p.reward_scale, terminated)
            buffer.set_return_bound(self.episode_slots, returns)
            self.episode_rewards, self.episode_slots = [], []

    def _stored_reward(self, reward: float, info: Mapping):
        """What the replay buffer keeps: the team reward, or each agent's own (``sac.reward_assignment``)."""
        if not self.per_agent_reward:
            return reward
        if "agent_rewards" not in info:
            raise ConfigError("sac.reward_assignment: got 'per_agent', but this env gives no info['agent_rewards']")
        return info["agent_rewards"]

    def _diagnostics(self, losses: Mapping[str, list[float]], actions: np.ndarray, at_wall: np.ndarray) -> dict:
        """This episode's row of diagnostics.csv: what the learner believes and how the agents move."""
        magnitude = np.abs(actions).mean(axis=(0, 1))  # per action component
        return {
            "variant": self.variant,
            "seed": self.seed,
            "episode": self.episode,
            "q_mean": _mean_or_nan(losses["q"]),
            "log_prob_mean": _mean_or_nan(losses["log_prob"]),
            "wall_share": float(np.mean(at_wall)),
            **{f"action_abs_{k}": float(magnitude[k]) for k in range(len(magnitude))},
            # With the Q filter: the share of demonstrated rows the critic let the actor clone in this episode.
            **({"cloned_share": _mean_or_nan(losses["cloned"])} if self.agent.params.demonstration_bc_q_filter else {}),
            # With the Monte Carlo bound: the share of target entries the realised return raised in this episode.
            **({"bound_share": _mean_or_nan(losses["bound"])} if self.agent.params.mc_return_bound else {}),
            # With the candidate search: the share of agents' rows whose best drawn action the actor was pulled to.
            **({"candidate_share": _mean_or_nan(losses["candidate"])} if self.agent.pulls_candidates else {}),
            # With the conservative gap: how far the critic rates the demonstrated actions above the policy's own.
            **(
                {"demonstration_gap": _mean_or_nan(losses["gap"])}
                if self.agent.params.demonstration_conservative
                else {}
            ),
        }

    def evaluate(self) -> dict:
        """Deterministic-policy episodes on the fixed held-out env seeds; returns a row of eval.csv."""
        returns, steps, successes, coverage = [], [], [], []
        for env_seed in eval_env_seeds(self.schedule.eval_episodes):
            ret, n, info = rollout(self.agent, self.eval_env, env_seed)
            returns.append(ret)
            steps.append(n)
            successes.append(info.get("outcome") == "success")
            coverage.append(float(info.get("coverage", math.nan)))
        return {
            "variant": self.variant,
            "seed": self.seed,
            "episode": self.episode,
            "return": float(np.mean(returns)),
            "steps": float(np.mean(steps)),
            "success_rate": float(np.mean(successes)),
            "coverage": float(np.mean(coverage)),
        }

    # ------------------------------------------------------------------ checkpoints
    def checkpoint_state(self, elapsed: float = 0.0) -> dict:
        """Everything a resumed run needs; ``elapsed`` is this session's wall time so far."""
        return {
            "config_hash": self.hash,
            "variant": self.variant,
            "seed": self.seed,
            "episode": self.episode,
            "env_steps": self.env_steps,
            "updates": self.updates,
            "since_update": self.since_update,
            "agent": self.agent.state_dict(),
            "buffer": self.buffer.state_dict(),
            "numpy_rng": json.dumps(self.rng.bit_generator.state),
            "torch_rng": torch.get_rng_state(),
            "episode_rows": json.dumps(self.episode_rows),
            "eval_rows": json.dumps(self.eval_rows),
            "diagnostic_rows": json.dumps(self.diagnostic_rows),
            "wall_seconds": self.wall_seconds + elapsed,
            **({"demonstration_steps": self.demonstration_steps} if self.demonstration_steps else {}),
            **(
                {
                    "demonstration_obs": torch.from_numpy(self.demonstrations.obs),
                    "demonstration_actions": torch.from_numpy(self.demonstrations.actions),
                }
                if self.demonstrations is not None
                else {}
            ),
            **(
                {"demonstration_buffer": self.demonstration_buffer.state_dict()}
                if self.demonstration_buffer is not None
                else {}
            ),
        }

    def save_checkpoint(self, path: Path, elapsed: float = 0.0) -> None:
        checkpoint_file.save(path, self.checkpoint_state(elapsed))

    def load_checkpoint(self, path: Path) -> None:
        """Restore every piece of run state; refuse a checkpoint of another run."""
        state = checkpoint_file.load(path, {"variant": self.variant, "seed": self.seed, "config_hash": self.hash})
        self.agent.load_state_dict(state["agent"])
        self.buffer.load_state_dict(state["buffer"])
        self.rng.bit_generator.state = json.loads(state["numpy_rng"])
        torch.set_rng_state(state["torch_rng"])
        self.episode, self.env_steps = int(state["episode"]), int(state["env_steps"])
        self.updates, self.since_update = int(state["updates"]), int(state["since_update"])
        self.episode_rows = json.loads(state["episode_rows"])
        self.eval_rows = json.loads(state["eval_rows"])
        self.diagnostic_rows = json.loads(state["diagnostic_rows"])
        self.wall_seconds = float(state["wall_seconds"])
        self.demonstration_steps = int(state.get("demonstration_steps", 0))
        if "demonstration_obs" in state:
            obs, actions = state["demonstration_obs"].numpy(), state["demonstration_actions"].numpy()
            self.demonstrations = Demonstrations(obs, actions, self.schedule.demonstrations)
        if self.demonstration_buffer is not None:
            self.demonstration_buffer.load_state_dict(state["demonstration_buffer"])
        self.resumed_from = self.episode

    # ------------------------------------------------------------------ the whole run
    def train(self, checkpoint: Path | None = None, progress: bool = True) -> None:
        """All remaining episodes, with evaluations and checkpoints on schedule."""
        s = self.schedule
        bar = tqdm(
            total=s.episodes,
            initial=self.episode,
            desc=f"{self.variant} seed {self.seed}",
            unit="ep",
            disable=not progress,
            file=sys.stderr,
            mininterval=1.0,
        )
        started = time.perf_counter()
        steps_at_start = self.env_steps
        if self.episode == 0 and s.demonstrations and not self.demonstration_steps:
            self.seed_replay()
        while self.episode < s.episodes:
            self.episode_rows.append(self.run_episode())
            if self.episode % s.eval_every == 0 or self.episode == s.episodes:
                self.eval_rows.append(self.evaluate())
            recent = self.episode_rows[-20:]
            elapsed = time.perf_counter() - started
            bar.set_postfix(
                ret=f"{self.episode_rows[-1]['return']:.1f}",
                success=f"{np.mean([r['success'] for r in recent]):.2f}",
                steps_per_s=f"{(self.env_steps - steps_at_start) / max(elapsed, 1e-9):.0f}",
                refresh=False,
            )
            bar.update(1)
            if checkpoint is not None and self.episode % s.checkpoint_every == 0 and self.episode < s.episodes:
                self.save_checkpoint(checkpoint, elapsed)
        bar.close()
        self.wall_seconds += time.perf_counter() - started

    def write_outputs(self, out_dir: Path) -> None:
        """episodes.csv, eval.csv, model.pt and provenance.json, each written atomically."""
        out_dir.mkdir(parents=True, exist_ok=True)
        write_text(
            out_dir / EPISODES_FILE, pd.DataFrame(self.episode_rows, columns=EPISODE_COLUMNS).to_csv(index=False)
        )
        write_text(out_dir / EVAL_FILE, pd.DataFrame(self.eval_rows, columns=EVAL_COLUMNS).to_csv(index=False))
        write_text(out_dir / DIAGNOSTICS_FILE, pd.DataFrame(self.diagnostic_rows).to_csv(index=False))
        save_model(out_dir / MODEL_FILE, self.agent, self.hash)
        write_provenance(out_dir, self.provenance())

    def provenance(self) -> dict:
        """Where, when-independent, and how fast: everything about the run that is not a result."""
        return {
            "variant": self.variant,
            "seed": self.seed,
            "config_hash": self.hash,
            **machine_provenance(),
            "wall_seconds": round(self.wall_seconds, 3),
            "episodes": self.episode,
            "env_steps": self.env_steps,
            "update_rounds": self.updates,
            "seconds_per_env_step": round(self.wall_seconds / max(self.env_steps, 1), 6),
            "resumed_from_episode": self.resumed_from,
            **({"demonstration_steps": self.demonstration_steps} if self.demonstration_steps else {}),
            **({ROUND_GFLOP_FIELD: self.round_gflop} if self.env_factory is None else {}),
        }

    @functools.cached_property
    def round_gflop(self) -> float:
        """GFLOP of one of this run's update rounds in the UAV world, counted on an agent of its own: what the compute
        claim multiplies by the update rounds, recorded so that its readers need not import torch."""
        from replication.learn import flops  # it builds agents with this module's critic_design_inputs

        return flops.round_gflop(self.variant, self.cfg["sac"], self.env)


def rollout(agent: SAC, env: gym.Env, env_seed: int, on_step: Callable | None = None) -> tuple[float, int, dict]:
    """One deterministic-policy episode; ``on_step(t, obs, action, reward, info)`` sees every step."""
    obs, info = env.reset(seed=env_seed)
    total, steps = 0.0, 0
    while True:
        action = agent.act(torch.from_numpy(obs), deterministic=True).numpy()
        obs, reward, terminated, truncated, info = env.step(action)
        total += float(reward)
        steps += 1
        if on_step is not None:
            on_step(steps, obs, action, float(reward), info)
        if terminated or truncated:
            return total, steps, info


def run(
    cfg: Mapping,
    variant: str,
    seed: int,
    out_dir: str | Path,
    checkpoint: str | Path | None = None,
    env_factory: Callable[[], gym.Env] | None = None,
    progress: bool = True,
) -> dict:
    """Train one run end to end (resuming from ``checkpoint`` if it exists) and write its outputs."""
    torch.set_num_threads(1)  # bits depend on the thread count; parallelism comes from running seeds side by side
    torch.set_flush_denormal(True)  # denormal floats in late training are slow on x86; flushing is deterministic
    out_dir = Path(out_dir)
    checkpoint = Path(checkpoint) if checkpoint is not None else None
    trainer = Trainer(cfg, variant, seed, env_factory)
    if checkpoint is not None and checkpoint.exists():
        trainer.load_checkpoint(checkpoint)
    trainer.train(checkpoint, progress=progress and os.environ.get("REPLICATION_NO_PROGRESS") is None)
    trainer.write_outputs(out_dir)
    if checkpoint is not None:
        checkpoint.unlink(missing_ok=True)
    return trainer.provenance()
