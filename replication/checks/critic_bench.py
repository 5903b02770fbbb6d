"""The critic bench: policy evaluation of a fixed behaviour, to judge a critic design in minutes without SAC.

A behaviour (the scripted or the straight controller, half the episodes each, or a trained policy) flies with the
training's noise and pulses on seeded training layouts; every UAV's realised discounted return G is recorded. The
critic is fitted exactly as SAC's training fits it (``replication.learn.critic_step``: the same sampling, target and
loss), with the behaviour's next action in place of the policy's and no entropy term, and then compared with G on
those layouts and on disjoint held-out ones. References: the same critic regressed on G (Monte Carlo), a per-UAV
classifier of "this step ends in an obstacle crash" on (o_i, a_i), and on request the behaviour's own Q by rollouts
(``exact_q``: what an exact critic would score). Metrics: ``replication.analysis.critic_bench``.
"""

from __future__ import annotations

import dataclasses
import functools
import time
from collections.abc import Callable, Mapping

import numpy as np
import pandas as pd
import torch
from torch import nn
from torch.nn import functional as F

from replication.analysis import critic_bench as metrics
from replication.config import deep_merge
from replication.errors import ConfigError
from replication.learn.counterfactual import TO_THE_END, candidate_actions, candidate_count, counterfactual_steps
from replication.learn.counterfactual import branch as counterfactual_branch
from replication.learn.critic_step import critic_step, demonstration_batch
from replication.learn.exploration import with_training_noise
from replication.learn.imitation import Demonstrations
from replication.learn.replay import ReplayBuffer, realised_returns
from replication.learn.sac import SAC, SACParams
from replication.learn.schedule import Schedule
from replication.learn.seeding import derive_seed
from replication.learn.train import (
    agent_events,
    critic_design_inputs,
    demonstration_steps,
    eval_env_seeds,
    uav_env_factory,
)
from replication.world import controllers

# Each design is one named knob overlay of the sac section (its one home: SACParams); "a+b" combines designs.
DESIGNS: dict[str, dict] = {
    "sac": {},  # SAC's critic as the paper's Algorithm 1 fits it
    "factored": {"critic_input": "factored"},
    "terminal25": {"critic_terminal_share": 0.25},
    "collision": {"collision_critic": "critic"},  # an event critic built like the task critic
    "collision_own": {"collision_critic": "own"},  # ... on agent i's own (o_i, a_i) only
    "completion_own": {"completion_critic": "own"},
    "mirror": {"critic_mirror": True},
    "decay": {"critic_weight_decay": 0.1},
    "hl_gauss": {"critic_value_bins": 81},  # over the default range [-10, 30]: bins half a unit wide
    "layer_norm": {"critic_layer_norm": True},
    # The network's size (hidden_sizes, paper §4.1: 256 x 256; it sizes the actor too, which the bench never fits)
    "narrow": {"hidden_sizes": [64, 64]},
    "wide": {"hidden_sizes": [512, 512]},
    "droq": {"critic_dropout": 0.01, "critic_layer_norm": True},  # DroQ's critic (Hiraoka et al. 2022)
    "redq": {"critic_ensemble": 10},  # REDQ's ensemble (Chen et al. 2021): 10 critics, the target's min over 2
    # Not a sac knob: the target as SAC's critic step takes it, a' ~ pi(o') of the policy that flew the dataset with
    # its entropy term (fit_td), in place of the recorded next action; datasets flown by a trained policy only.
    "policy_target": {},
    # Not a sac knob either: the config's train.demonstrations scripted episodes fitted on beside the data, and with
    # sac.demonstration_conservative the conservative gap on their states, as a run's critic step has them (fit_td).
    "demonstrations": {},
}
POLICY_TARGET, DEMONSTRATIONS = "policy_target", "demonstrations"
REFERENCES = ("monte_carlo", "classifier")  # fits that are not SAC's: what the critic's inputs allow
# What ``read_pairs`` reads off a critic (or the classifier) in the crash windows: the detour, the slope and its
# agreement with the exact one, the argmax over candidate actions; one row a critic
READ_COLUMNS = list(
    dict.fromkeys(metrics.DETOUR_COLUMNS + metrics.SLOPE_COLUMNS + metrics.AGREEMENT_COLUMNS + metrics.ARGMAX_COLUMNS)
)
TURN = 1  # the turn rate's index in a UAV's action [speed change, turn rate]
SLOPE_STEP = 0.1  # exact_slope's finite difference, in action units (the box is [-1, 1]; a turn of pi/60 rad)
HELDOUT_SEED_COUNT = 205  # the DAG's held-out evaluation seeds, which the bench's layouts must avoid


def design_overlay(name: str) -> dict:
    """The sac overlay of a design name ("a+b+..." merges its parts); ConfigError naming an unknown part."""
    overlay: dict = {}
    for part in name.split("+"):
        if part not in DESIGNS:
            raise ConfigError(f"--designs: got {part!r} in {name!r}, expected one of {', '.join(DESIGNS)} (or a+b)")
        overlay.update(DESIGNS[part])
    return overlay


@dataclasses.dataclass(frozen=True)
class Sizes:
    """How big a bench run is: episodes fitted and held out, updates, how often the curve is measured."""

    train_episodes: int = 400
    heldout_episodes: int = 400
    updates: int = 8000
    curve_every: int = 1000
    hidden_sizes: tuple[int, ...] | None = None  # None: the config's (the paper's 2 x 256)


QUICK = Sizes(train_episodes=12, heldout_episodes=16, updates=60, curve_every=30, hidden_sizes=(16, 16))


@dataclasses.dataclass
class Episodes:
    """Transitions of many episodes, flat: row arrays with the episode each belongs to and its per-UAV labels."""

    obs: np.ndarray  # (T, N, obs_dim)
    action: np.ndarray  # (T, N, act_dim)
    reward: np.ndarray  # (T, N) per agent, or (T,) the team's: what the replay stores
    next_obs: np.ndarray
    next_action: np.ndarray  # the behaviour's action at next_obs
    terminated: np.ndarray  # (T,)
    collided: np.ndarray  # (T, N) the event critics' flags
    reached: np.ndarray  # (T, N)
    returns: np.ndarray  # (T, N) G_i, scaled and discounted as the TD target; -inf in truncated episodes
    episode: np.ndarray  # (T,)
    steps_to_end: np.ndarray  # (T,) 0 at an episode's last transition
    ending: np.ndarray  # (T, N) str: how the episode ended for UAV i (metrics.SUCCESS, metrics.CRASH or "other")

    @property
    def count(self) -> int:
        return int(self.episode.max()) + 1 if len(self.episode) else 0

    def first(self, episodes: int) -> Episodes:
        """The transitions of the first ``episodes`` episodes."""
        keep = self.episode < episodes
        return Episodes(**{f.name: getattr(self, f.name)[keep] for f in dataclasses.fields(self)})

    def joined(self, other: Episodes | None) -> Episodes:
        """These transitions followed by ``other``'s (None: these alone)."""
        if other is None:
            return self
        fields = dataclasses.fields(self)
        return Episodes(**{f.name: np.concatenate([getattr(self, f.name), getattr(other, f.name)]) for f in fields})


def layouts(split: str, count: int) -> list[int]:
    """Env seeds of the bench's training or held-out layouts, disjoint from each other and from the DAG's held-out
    evaluation seeds (checked)."""
    seeds = [derive_seed(0, f"critic_bench_{split}", k) for k in range(count)]
    other = "heldout" if split == "train" else "train"
    elsewhere = {derive_seed(0, f"critic_bench_{other}", k) for k in range(count)}
    elsewhere |= set(eval_env_seeds(HELDOUT_SEED_COUNT))
    clash = set(seeds) & elsewhere
    if clash:
        raise ConfigError(f"critic bench {split} layouts: seeds {sorted(clash)} are also used elsewhere")
    return seeds


# (obs, episode index, that episode's noise generator) -> the action flown
Behaviour = Callable[[np.ndarray, int, np.random.Generator], np.ndarray]


def controller_mix(cfg: Mapping) -> Behaviour:
    """Scripted on even episodes, straight on odd ones, flown with the training's noise and pulses."""
    env = uav_env_factory(cfg)()
    scripted, straight = controllers.scripted(env.params), controllers.straight(env.params)
    bias = np.asarray(cfg["exploration"]["action_bias"], dtype=np.float32)

    def act(obs: np.ndarray, episode: int, rng: np.random.Generator) -> np.ndarray:
        label = (scripted if episode % 2 == 0 else straight)(obs)
        return with_training_noise(label, rng, cfg["exploration"], bias)

    return act


def trained_policy(cfg: Mapping, agent: SAC) -> Behaviour:
    """A trained actor flown as training flies it: its sample with the training's noise (before the tanh or after,
    as ``exploration.noise_placement`` says) and pulses."""
    bias = np.asarray(cfg["exploration"]["action_bias"], dtype=np.float32)
    before_tanh = cfg["exploration"]["noise_placement"] == "before_tanh"
    sample = agent.act_before_squash if before_tanh else agent.act

    def act(obs: np.ndarray, episode: int, rng: np.random.Generator) -> np.ndarray:
        return with_training_noise(sample(torch.from_numpy(obs)).numpy(), rng, cfg["exploration"], bias, before_tanh)

    return act


def collect(cfg: Mapping, behaviour: Behaviour, split: str, count: int) -> Episodes:
    """Fly ``behaviour`` once on each of ``count`` layouts of a split in the training env, each episode with its own
    noise streams, numpy's and the policy's own torch sampling (so an episode's data is the same in every process
    and does not depend on how many were flown); every transition with its returns."""
    with torch.random.fork_rng():  # the global stream is left as it was for what follows
        return _collect(cfg, behaviour, split, count)


def _collect(cfg: Mapping, behaviour: Behaviour, split: str, count: int) -> Episodes:
    env = uav_env_factory(cfg)()
    per_agent = cfg["sac"]["reward_assignment"] == "per_agent"
    gamma, scale = cfg["sac"]["gamma"], cfg["sac"]["reward_scale"]
    rows: dict[str, list] = {f.name: [] for f in dataclasses.fields(Episodes)}
    for k, env_seed in enumerate(layouts(split, count)):
        rng = np.random.default_rng(derive_seed(1, f"critic_bench_{split}_noise", k))
        torch.manual_seed(derive_seed(1, f"critic_bench_{split}_policy", k))
        obs, _ = env.reset(seed=env_seed)
        action = behaviour(obs, k, rng)
        start = len(rows["obs"])
        while True:
            next_obs, reward, terminated, truncated, info = env.step(action)
            next_action = behaviour(next_obs, k, rng)
            stored = info["agent_rewards"] if per_agent else reward
            for name, value in (
                ("obs", obs),
                ("action", action),
                ("reward", stored),
                ("next_obs", next_obs),
                ("next_action", next_action),
                ("terminated", float(terminated)),
                *((name, flags.astype(np.float32)) for name, flags in agent_events(info).items()),
                ("episode", k),
            ):
                rows[name].append(value)
            if terminated or truncated:
                break
            obs, action = next_obs, next_action
        steps = len(rows["obs"]) - start
        rewards = np.asarray(rows["reward"][start:], dtype=np.float64)
        team = realised_returns(rewards, gamma, scale, terminated)
        returns = team if per_agent else np.repeat(team[:, None], env.params.n_uavs, axis=1)
        rows["returns"].extend(returns.astype(np.float32))
        rows["steps_to_end"].extend(range(steps - 1, -1, -1))
        ending = metrics.endings(info["outcome"], info["reward_terms"]["completion"] > 0, info["collided"])
        rows["ending"].extend([ending] * steps)
    return _as_episodes(rows)


def counterfactuals(cfg: Mapping, behaviour: Behaviour, data: Episodes, split: str) -> Episodes | None:
    """``train.counterfactual_actions`` branches off each flown step of ``data`` (None without the knob), as training
    stores them in its replay (``replication.learn.counterfactual``: one UAV's action redrawn uniformly, the others as
    flown, from the flown state; with ``train.counterfactual_horizon`` H, flown on by the behaviour for up to H - 1
    more steps), each step with the behaviour's next action as a'; never flown, so their returns are unknown (-inf)
    and no metric reads them: they are fitted on, not measured."""
    schedule = Schedule.from_config(cfg)
    if not schedule.counterfactual_actions:
        return None
    with torch.random.fork_rng():  # a policy's sampling: seeded per episode below, the global stream kept
        return _counterfactuals(
            cfg, behaviour, data, split, schedule.counterfactual_actions, schedule.counterfactual_horizon
        )


def _counterfactuals(
    cfg: Mapping, behaviour: Behaviour, data: Episodes, split: str, count: int, horizon: int
) -> Episodes:
    env = uav_env_factory(cfg)()
    rows: dict[str, list] = {f.name: [] for f in dataclasses.fields(Episodes)}
    for k, env_seed in enumerate(layouts(split, data.count)):
        rng = np.random.default_rng(derive_seed(1, f"critic_bench_{split}_counterfactual", k))
        torch.manual_seed(derive_seed(1, f"critic_bench_{split}_counterfactual_policy", k))
        flown = np.flatnonzero(data.episode == k)
        for t, row in enumerate(flown):
            past, policy = list(data.action[flown[:t]]), functools.partial(behaviour, episode=k, rng=rng)
            steps = counterfactual_steps(
                env, env_seed, past, data.obs[row], data.action[row], rng, count, horizon, policy
            )
            _add_branches(cfg, rows, list(steps), policy, k)
    return _as_episodes(rows)


def window_branches(cfg: Mapping, behaviour: Behaviour, data: Episodes, split: str, copies: int, side: int) -> Episodes:
    """At every crash-window pair of ``data`` (``detour_pairs``), each of the argmax read's candidates
    (``candidate_actions``) flown on by the behaviour to the episode's end, ``copies`` times: what the exact
    candidate values are made of, one rollout of each per copy, as data to fit on (returns unknown, as
    ``counterfactuals``'). Where a critic fitted on them orders the candidates at these pairs but not at held-out ones,
    it has memorised the order rather than learned it."""
    with torch.random.fork_rng():
        env, seeds = uav_env_factory(cfg)(), layouts(split, data.count)
        rows: dict[str, list] = {f.name: [] for f in dataclasses.fields(Episodes)}
        for p, (row, uav) in enumerate(zip(*detour_pairs(cfg, data)[:2], strict=True)):
            k = int(data.episode[row])
            rng = np.random.default_rng(derive_seed(1, f"critic_bench_{split}_window_branch", p))
            torch.manual_seed(derive_seed(1, f"critic_bench_{split}_window_branch_policy", p))
            past = list(data.action[(data.episode == k) & (np.arange(len(data.episode)) < row)])
            policy = functools.partial(behaviour, episode=k, rng=rng)
            for first in np.tile(candidate_actions(data.action[row], uav, side), (copies, 1, 1)):
                steps = counterfactual_branch(env, seeds[k], past, data.obs[row], first, TO_THE_END, policy)
                _add_branches(cfg, rows, list(steps), policy, k)
        return _as_episodes(rows)


def _add_branches(cfg: Mapping, rows: dict[str, list], steps: list, policy: Callable, episode: int) -> None:
    """Each step of ``steps`` (one or more branches, in order) into ``rows``, with a' the branch's next action where
    it flies on and the behaviour's action at its last state where it stops."""
    per_agent = cfg["sac"]["reward_assignment"] == "per_agent"
    for j, step in enumerate(steps):
        flies_on = j + 1 < len(steps) and steps[j + 1].depth > 0
        _add_unscored(rows, step, steps[j + 1].action if flies_on else policy(step.next_obs), episode, per_agent)


def _add_unscored(rows: dict[str, list], step, next_action: np.ndarray, episode: int, per_agent: bool) -> None:
    """One transition that is fitted on and never scored (a branch's, a demonstration's: its return unknown) into
    ``rows``, with ``next_action`` as its a'."""
    n_uavs = step.obs.shape[0]
    for name, value in (
        ("obs", step.obs),
        ("action", step.action),
        ("reward", step.info["agent_rewards"] if per_agent else step.reward),
        ("next_obs", step.next_obs),
        ("next_action", next_action),
        ("terminated", float(step.terminated)),
        *((name, flags.astype(np.float32)) for name, flags in agent_events(step.info).items()),
        ("returns", np.full(n_uavs, -np.inf, dtype=np.float32)),
        ("episode", episode),
        ("steps_to_end", -1),
        ("ending", [metrics.OTHER] * n_uavs),
    ):
        rows[name].append(value)


def _as_episodes(rows: dict[str, list]) -> Episodes:
    """Row lists by field name as Episodes, the fields the replay stores in float32."""
    arrays = {name: np.asarray(values) for name, values in rows.items()}
    for name in ("obs", "action", "reward", "next_obs", "next_action", "collided", "reached", "terminated"):
        arrays[name] = arrays[name].astype(np.float32)
    return Episodes(**arrays)


def _buffer(data: Episodes, params: SACParams, next_action: bool = True) -> ReplayBuffer:
    """A replay holding ``data`` as training's replay holds it, plus the behaviour's next actions (unless told not
    to: then the target draws a' from the agent's actor, as in training)."""
    _, n, obs_dim = data.obs.shape
    buffer = ReplayBuffer(
        len(data.obs),
        n,
        obs_dim,
        data.action.shape[2],
        per_agent_reward=data.reward.ndim == 2,
        with_collided=params.collision_critic != "none",
        with_reached=params.completion_critic != "none",
        with_next_action=next_action,
    )
    for t in range(len(data.obs)):
        buffer.add(
            data.obs[t],
            data.action[t],
            data.reward[t],
            data.next_obs[t],
            bool(data.terminated[t]),
            collided=data.collided[t],
            reached=data.reached[t],
            next_action=data.next_action[t] if next_action else None,
        )
    return buffer


def _agent(cfg: Mapping, variant: str, design: str, sizes: Sizes, shape: tuple[int, int, int], seed: int) -> SAC:
    sac_cfg = deep_merge(cfg["sac"], design_overlay(design))
    if sizes.hidden_sizes is not None:
        sac_cfg["hidden_sizes"] = list(sizes.hidden_sizes)
    params = SACParams.from_config(sac_cfg)
    if params.n_step != 1:
        raise ConfigError(f"sac.n_step: got {params.n_step}, the critic bench fits one-step targets only")
    torch.manual_seed(derive_seed(seed, "critic_bench_torch"))
    return SAC(variant, *shape, params, **critic_design_inputs(uav_env_factory(cfg)()))


@torch.no_grad()
def predict(agent: SAC, data: Episodes, chunk: int = 4096) -> np.ndarray:
    """min_k Q_k(o, a)_i (an ensemble's mean) for every transition and UAV: (T, N), what the actor would read."""
    with agent.evaluating():
        parts = [
            agent.read(agent.q(torch.from_numpy(data.obs[i : i + chunk]), torch.from_numpy(data.action[i : i + chunk])))
            for i in range(0, len(data.obs), chunk)
        ]
    return torch.cat(parts).numpy().astype(np.float64)


def fit_td(
    cfg: Mapping,
    variant: str,
    design: str,
    train: Episodes,
    heldout: Episodes,
    sizes: Sizes,
    seed: int = 0,
    counterfactual: Episodes | None = None,
    policy: SAC | None = None,
) -> tuple[SAC, list[dict]]:
    """The critic fitted by SAC's own critic step, ``sizes.updates`` times, on ``train`` and the ``counterfactual``
    transitions beside it (``counterfactuals``); the AUC curve against updates, measured on ``train``'s flown ones.
    A design with ``policy_target`` evaluates ``policy`` (the trained agent that flew ``train``) as SAC's target does:
    a' ~ pi(o') with its entropy term, in place of the recorded next action; one with ``demonstrations`` fits the
    config's scripted demonstrations beside the data (``demonstrated``), as a run's replay holds them."""
    agent = _agent(cfg, variant, design, sizes, train.obs.shape[1:] + train.action.shape[2:], seed)
    parts = design.split("+")
    sampled = POLICY_TARGET in parts
    if sampled:
        _evaluate(agent, policy, design)
    fitted, apart, gap = train.joined(counterfactual), None, None
    if DEMONSTRATIONS in parts:
        shown, gap = demonstrated(cfg, agent.params, design)
        if agent.params.demonstration_share:  # RLPD: their own buffer, a set share of each batch
            apart = _buffer(shown, agent.params, next_action=not sampled)
        else:
            fitted = fitted.joined(shown)
    buffer = _buffer(fitted, agent.params, next_action=not sampled)
    rng = np.random.default_rng(derive_seed(seed, "critic_bench_batches"))
    draw = None if gap is None else functools.partial(demonstration_batch, gap, rng, agent.params.batch_size)
    curve = []
    for update in range(1, sizes.updates + 1):
        critic_step(agent, buffer, rng, apart, draw)
        agent.update_target()
        if update % sizes.curve_every == 0 or update == sizes.updates:
            for split, data in (("train", train), ("heldout", heldout)):
                scores = metrics.measure(predict(agent, data), data)
                curve.append({"split": split, "updates": update, **scores})
    return agent, curve


def check_design(cfg: Mapping, design: str) -> None:
    """ConfigError naming ``design`` where the config cannot fit it: ``demonstrations`` without
    ``train.demonstrations``, or with ``sac.demonstration_conservative`` but no ``policy_target`` (the gap compares
    the scripted actions with the policy's, and the bench's own actor is untrained)."""
    parts = design.split("+")
    if DEMONSTRATIONS not in parts:
        return
    if not Schedule.from_config(cfg).demonstrations:
        raise ConfigError(
            f"--designs: got {design!r}, whose {DEMONSTRATIONS} needs train.demonstrations > 0 in the config"
            " (a --scenario that seeds them)"
        )
    conservative = SACParams.from_config(deep_merge(cfg["sac"], design_overlay(design))).demonstration_conservative
    if conservative and POLICY_TARGET not in parts:
        raise ConfigError(
            f"--designs: got {design!r}: the config's sac.demonstration_conservative compares the scripted actions with"
            f" the policy's, expected {POLICY_TARGET} beside {DEMONSTRATIONS}"
        )


def demonstrated(cfg: Mapping, params: SACParams, design: str, seed: int = 0) -> tuple[Episodes, Demonstrations | None]:
    """The ``train.demonstrations`` scripted episodes a run of ``seed`` seeds its replay with
    (``learn.train.demonstration_steps``), as rows to fit on (returns unknown; a' the next action flown, the clean
    scripted action where an episode ends), and with ``sac.demonstration_conservative`` their states and clean actions
    for the conservative gap; ConfigError where the config seeds none, or where the gap would compare the scripted
    actions with an untrained actor's (the gap needs ``policy_target``)."""
    check_design(cfg, design)
    schedule = Schedule.from_config(cfg)
    env = uav_env_factory(cfg)()
    expert = controllers.scripted(env.params)
    steps = list(demonstration_steps(cfg, schedule, seed, env))
    rows: dict[str, list] = {f.name: [] for f in dataclasses.fields(Episodes)}
    per_agent = cfg["sac"]["reward_assignment"] == "per_agent"
    episode = 0
    for j, step in enumerate(steps):
        over = step.terminated or step.truncated
        _add_unscored(rows, step, expert(step.next_obs) if over else steps[j + 1].action, episode, per_agent)
        episode += over
    states = None
    if params.demonstration_conservative:
        seen = np.stack([step.obs for step in steps]).astype(np.float32)
        labels = np.stack([step.label for step in steps]).astype(np.float32)
        states = Demonstrations(seen, labels, schedule.demonstrations)
    return _as_episodes(rows), states


def _evaluate(agent: SAC, policy: SAC | None, design: str) -> None:
    """Point ``agent``'s target at ``policy``: its actor draws a' and its alpha weighs the entropy term (the critic step
    never steps the actor); ConfigError where the dataset was not flown by a trained policy."""
    if policy is None:
        raise ConfigError(
            f"--designs: got {design!r}, whose {POLICY_TARGET} needs a dataset flown by a trained policy"
            " (--datasets policy), not a controller"
        )
    agent.actor, agent.learns_alpha = policy.actor, policy.learns_alpha
    if policy.learns_alpha:
        agent.log_alpha = policy.log_alpha.detach()
    else:
        agent.params = dataclasses.replace(agent.params, alpha=policy.params.alpha)


def fit_monte_carlo(cfg: Mapping, variant: str, train: Episodes, sizes: Sizes, seed: int = 0) -> SAC:
    """The reference: SAC's critic (the paper's design) regressed on G directly, by MSE, on terminated episodes."""
    agent = _agent(cfg, variant, "sac", sizes, train.obs.shape[1:] + train.action.shape[2:], seed)
    known = np.flatnonzero(np.isfinite(train.returns).all(axis=1))
    rng = np.random.default_rng(derive_seed(seed, "critic_bench_batches"))
    for _ in range(sizes.updates):
        idx = known[rng.integers(0, len(known), size=agent.params.batch_size)]
        q = agent.critic(torch.from_numpy(train.obs[idx]), torch.from_numpy(train.action[idx]))[0]
        g = torch.from_numpy(train.returns[idx])
        loss = 0.5 * (F.mse_loss(q[0], g) + F.mse_loss(q[1], g))
        agent.critic_optimizer.zero_grad(set_to_none=True)
        loss.backward()
        agent.critic_optimizer.step()
    return agent


class CrashClassifier(nn.Module):
    """p(this step ends in an obstacle crash for UAV i | o_i, a_i): one MLP per UAV row, shared."""

    def __init__(self, obs_dim: int, act_dim: int, hidden_sizes: tuple[int, ...]):
        super().__init__()
        sizes = [obs_dim + act_dim, *hidden_sizes]
        layers: list[nn.Module] = []
        for a, b in zip(sizes[:-1], sizes[1:], strict=True):
            layers += [nn.Linear(a, b), nn.ReLU()]
        self.net = nn.Sequential(*layers, nn.Linear(sizes[-1], 1))

    def forward(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        return self.net(torch.cat((obs, action), dim=-1)).squeeze(-1)


def fit_classifier(cfg: Mapping, train: Episodes, sizes: Sizes, seed: int = 0) -> CrashClassifier:
    """The reference: a per-UAV crash classifier, balanced binary cross-entropy, the critic's batch and optimiser."""
    torch.manual_seed(derive_seed(seed, "critic_bench_classifier"))
    hidden = sizes.hidden_sizes or tuple(cfg["sac"]["hidden_sizes"])
    model = CrashClassifier(train.obs.shape[2], train.action.shape[2], hidden)
    optimizer = torch.optim.Adam(model.parameters(), lr=cfg["sac"]["critic_lr"])
    label = torch.from_numpy(metrics.crash_step(train).astype(np.float32))
    positives = float(label.sum())
    weight = torch.tensor((label.numel() - positives) / max(positives, 1.0))
    rng = np.random.default_rng(derive_seed(seed, "critic_bench_batches"))
    for _ in range(sizes.updates):
        idx = rng.integers(0, len(train.obs), size=cfg["sac"]["batch_size"])
        logits = model(torch.from_numpy(train.obs[idx]), torch.from_numpy(train.action[idx]))
        loss = F.binary_cross_entropy_with_logits(logits, label[idx], pos_weight=weight)
        optimizer.zero_grad(set_to_none=True)
        loss.backward()
        optimizer.step()
    return model


@torch.no_grad()
def safety_score(model: CrashClassifier, data: Episodes) -> np.ndarray:
    """-p(crash) per transition and UAV: ranks safe steps above crashing ones, as a good Q would."""
    return -torch.sigmoid(model(torch.from_numpy(data.obs), torch.from_numpy(data.action))).numpy().astype(np.float64)


def exact_q(cfg: Mapping, behaviour: Behaviour, data: Episodes, split: str, rollouts: int) -> np.ndarray:
    """Q of the behaviour itself, Q^b(o_t, a_t) (T, N), estimated by ``rollouts`` continuations from each of the last
    ``LAST_STEPS`` steps of every episode that ends in a success or a crash (NaN elsewhere): each replays the episode
    from its layout with the actions flown (checked against the observations), flies a_t, then the behaviour with
    fresh noise to the episode's end (a continuation cut by the step limit keeps the return it had). What an exact
    critic scores there, so its spread ratio is the most the metric allows: below 1 where the noise still decides
    the outcome. (The env is replayed, not copied: its state arrays are views, which a deep copy would part.)"""
    env = uav_env_factory(cfg)()
    per_agent = cfg["sac"]["reward_assignment"] == "per_agent"
    gamma, scale = cfg["sac"]["gamma"], cfg["sac"]["reward_scale"]
    seeds = layouts(split, data.count)
    out = np.full(data.returns.shape, np.nan)
    with torch.random.fork_rng():  # a policy's own sampling draws from torch: the bench's fits stay as they were
        for k in range(data.count):
            rows = np.flatnonzero(data.episode == k)
            if (data.ending[rows[-1]] == metrics.OTHER).all():
                continue
            for t in np.flatnonzero(data.steps_to_end[rows] < metrics.LAST_STEPS):
                start = (env, seeds[k], data, rows[: t + 1], split, k, t)
                returns = _rollouts(*start, data.action[rows[t]], behaviour, "rollout", rollouts, gamma, per_agent)
                g = np.mean(returns, axis=0) * scale
                out[rows[t]] = g if per_agent else np.full(out.shape[1], g)
    return out


def _replay(env, env_seed: int, data: Episodes, rows: np.ndarray, name: str) -> None:
    """``env`` reset to the layout and flown by the recorded actions of ``rows`` but the last, to its observation."""
    obs, _ = env.reset(seed=env_seed)
    for step, row in enumerate(rows):
        if not np.array_equal(obs, data.obs[row]):
            raise RuntimeError(f"{name}: the replay left the flown path at step {step}")
        if step < len(rows) - 1:
            obs = env.step(data.action[row])[0]


def _rollouts(
    env,
    env_seed: int,
    data: Episodes,
    rows: np.ndarray,
    split: str,
    episode: int,
    t: int,
    action: np.ndarray,
    behaviour: Behaviour,
    purpose: str,
    count: int,
    gamma: float,
    per_agent: bool,
) -> list[np.ndarray]:
    """``count`` continuations (``_continuation``) from step ``t`` of an episode replayed to it (``_replay`` of
    ``rows``), each on its own noise, numpy's and torch's, seeded by ``purpose``, the episode, the step and its
    index: the same noise for every action flown there (common random numbers)."""
    returns = []
    for r in range(count):
        _replay(env, env_seed, data, rows, f"critic bench {split} episode {episode}")
        rng = np.random.default_rng(derive_seed(2, f"critic_bench_{split}_{purpose}", episode, t, r))
        torch.manual_seed(derive_seed(2, f"critic_bench_{split}_{purpose}_torch", episode, t, r))
        returns.append(_continuation(env, action, behaviour, episode, rng, gamma, per_agent))
    return returns


def _continuation(
    env, action: np.ndarray, behaviour: Behaviour, episode: int, rng: np.random.Generator, gamma: float, per_agent: bool
) -> np.ndarray:
    """sum_j gamma^j r_{t+j} (unscaled) of one continuation: ``action`` first, then ``behaviour`` to the end."""
    total, discount = 0.0, 1.0
    while True:
        obs, reward, terminated, truncated, info = env.step(action)
        total = total + discount * np.asarray(info["agent_rewards"] if per_agent else reward, dtype=np.float64)
        if terminated or truncated:
            return total
        discount *= gamma
        action = behaviour(obs, episode, rng)


def _rows(key: dict, scores: Mapping[str, Mapping], episodes: int, updates: int, seconds: float) -> list[dict]:
    """Summary rows of one fit: ``scores`` by split."""
    return [metrics.row({**key, "split": s}, episodes, updates, v, round(seconds, 1)) for s, v in scores.items()]


def _at_end(curve: list[dict]) -> dict[str, dict]:
    """The scores by split at a fit's last update: the curve's final points, which already measured them."""
    last = curve[-1]["updates"]
    return {point["split"]: point for point in curve if point["updates"] == last}


def _q_scores(agent: SAC, splits: Mapping[str, Episodes]) -> dict[str, dict]:
    return {split: metrics.measure(predict(agent, data), data) for split, data in splits.items()}


def detour_pairs(cfg: Mapping, data: Episodes, offset: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(rows, UAVs, joint actions) of every (step, UAV) in a crash window (``metrics.crash_window``, ``offset`` steps
    before the last ones): the flown joint action with that UAV's replaced by the scripted controller's there, the
    others' as flown."""
    rows, uavs = np.nonzero(metrics.crash_window(data, offset))
    scripted = controllers.scripted(uav_env_factory(cfg)().params)
    instead = data.action[rows].copy()
    for k, (row, uav) in enumerate(zip(rows, uavs, strict=True)):
        instead[k, uav] = scripted(data.obs[row])[uav]
    return rows, uavs, instead


def critic_detour(agent: SAC, cfg: Mapping, data: Episodes, *reads, **named) -> dict[str, float]:
    """``read_pairs`` of a critic's read Q_i (min_k, or the ensemble's mean), in evaluation mode; ``reads`` and
    ``named`` are read_pairs' (the exact gradient, the window offset, the grid side, the exact candidate values)."""
    with agent.evaluating():
        return read_pairs(lambda o, a: agent.read(agent.q(o, a)), cfg, data, *reads, **named)


# (observations (B, N, obs_dim), joint actions (B, N, act_dim)) -> a differentiable score per UAV (B, N), higher better
Score = Callable[[torch.Tensor, torch.Tensor], torch.Tensor]


def read_pairs(
    score: Score,
    cfg: Mapping,
    data: Episodes,
    exact_gradient: np.ndarray | None = None,
    offset: int = 0,
    grid: int = 0,
    exact_values: np.ndarray | None = None,
) -> dict[str, float]:
    """Reads of a score of (o, a) per UAV (a critic's Q_i, or the crash classifier's safety) in each crash window:
    ``metrics.detour`` (the flown action against the scripted one) and ``metrics.slope`` (d score_i/da_i at the flown
    action against the step to the scripted one); given the behaviour's own gradient there (``exact_slope``), also
    ``metrics.slope_agreement`` with it; given a ``grid`` side, ``metrics.argmax_read`` over ``candidate_actions``
    (scored by the behaviour's own Q of each candidate, ``exact_candidates``, where given). ``offset``: the crash
    window's (``detour_pairs``)."""
    rows, uavs, instead = detour_pairs(cfg, data, offset)
    obs, flown_action = torch.from_numpy(data.obs[rows]), torch.from_numpy(data.action[rows])
    pick = np.arange(len(rows))
    with torch.no_grad():
        flown = score(obs, flown_action).numpy()
        other = score(obs, torch.from_numpy(instead)).numpy()
    gradient = _own_slope(score, obs, flown_action, uavs)
    step = instead[pick, uavs] - data.action[rows][pick, uavs]
    read = {**metrics.detour(flown[pick, uavs], other[pick, uavs]), **metrics.slope(gradient, step)}
    if exact_gradient is not None:
        read |= metrics.slope_agreement(gradient, exact_gradient)
    if grid:
        read |= _argmax(score, data, rows, uavs, instead, grid, exact_values)
    return read


def _argmax(
    score: Score,
    data: Episodes,
    rows: np.ndarray,
    uavs: np.ndarray,
    instead: np.ndarray,
    side: int,
    exact_values: np.ndarray | None,
) -> dict[str, float]:
    """``metrics.argmax_read`` of ``score`` over each pair's ``candidate_actions``, one batch for all pairs."""
    joint, pick = _pair_candidates(data, rows, uavs, side), np.arange(len(rows))
    obs = torch.from_numpy(np.repeat(data.obs[rows], joint.shape[1], axis=0))
    with torch.no_grad():
        q = score(obs, torch.from_numpy(joint.reshape(-1, *joint.shape[2:]))).numpy()
    values = q.reshape(*joint.shape[:2], -1)[pick, :, uavs]
    return metrics.argmax_read(values, joint[pick, :, uavs, TURN], instead[pick, uavs, TURN], exact_values)


def _pair_candidates(data: Episodes, rows: np.ndarray, uavs: np.ndarray, side: int) -> np.ndarray:
    """``candidate_actions`` of every pair (row, UAV), stacked: (P, 1 + side^2, N, act_dim)."""
    joint = [candidate_actions(data.action[r], u, side) for r, u in zip(rows, uavs, strict=True)]
    return np.asarray(joint, dtype=np.float32).reshape(len(rows), candidate_count(side), *data.action.shape[1:])


def _own_slope(score: Score, obs: torch.Tensor, action: torch.Tensor, uavs: np.ndarray) -> np.ndarray:
    """d score_i/da_i at ``action`` (P, N, act_dim), for UAV ``uavs[p]`` of each row p: (P, act_dim)."""
    pick = np.arange(len(uavs))
    if not len(uavs):
        return np.zeros((0, action.shape[-1]))
    drawn = action.clone().requires_grad_(True)
    (gradient,) = torch.autograd.grad(score(obs, drawn)[pick, uavs].sum(), drawn)
    return gradient[pick, uavs].numpy()


def _pair_rollouts(
    cfg: Mapping, behaviour: Behaviour, data: Episodes, split: str, rollouts: int, purpose: str, offset: int
):
    """Each crash-window pair of ``detour_pairs``, in order: (UAV, the joint action flown, the scripted one there,
    ``returns(action)``: that UAV's unscaled discounted return of each of ``rollouts`` continuations from the pair's
    step with ``action`` first, on the noise ``purpose`` seeds for the pair, the same for every action)."""
    env = uav_env_factory(cfg)()
    per_agent = cfg["sac"]["reward_assignment"] == "per_agent"
    gamma, seeds = cfg["sac"]["gamma"], layouts(split, data.count)
    rows, uavs, instead = detour_pairs(cfg, data, offset)
    for k, (row, uav) in enumerate(zip(rows, uavs, strict=True)):
        episode = int(data.episode[row])
        steps = np.flatnonzero(data.episode == episode)
        t = int(np.flatnonzero(steps == row)[0])
        start = (env, seeds[episode], data, steps[: t + 1], split, episode, t)

        def returns(action: np.ndarray, start=start, uav=uav) -> np.ndarray:
            flown = _rollouts(*start, action, behaviour, purpose, rollouts, gamma, per_agent)
            return np.asarray([g[uav] if per_agent else g for g in flown])

        yield uav, data.action[row], instead[k], returns


def exact_candidates(
    cfg: Mapping, behaviour: Behaviour, data: Episodes, split: str, rollouts: int, side: int, offset: int = 0
) -> tuple[np.ndarray, np.ndarray]:
    """The behaviour's own Q of every ``candidate_actions`` at each crash-window pair (P, 1 + side^2), scaled as the
    critic's Q: ``rollouts`` continuations of each, all on the pair's same noise (common random numbers), so that
    the argmax read of any critic over the same candidates can be scored by what its choice truly gains. Returned
    twice, from the even and the odd rollouts each (their mean is the value): a choice made on one half and scored
    on the other is not flattered by the noise it was chosen on."""
    scale, halves = cfg["sac"]["reward_scale"], []
    with torch.random.fork_rng():
        for uav, flown, _, returns in _pair_rollouts(cfg, behaviour, data, split, rollouts, "argmax", offset):
            flown_returns = [returns(a) * scale for a in candidate_actions(flown, uav, side)]
            halves.append([[g[0::2].mean(), g[1::2].mean()] for g in flown_returns])
    halves = np.asarray(halves, dtype=np.float64).reshape(-1, candidate_count(side), 2)
    return halves[..., 0], halves[..., 1]


def exact_detour(
    cfg: Mapping, behaviour: Behaviour, data: Episodes, split: str, rollouts: int, offset: int = 0
) -> dict[str, float]:
    """``metrics.detour`` of the behaviour's own Q by rollouts, scaled as the critic's Q: from each crash window's
    step, the flown action and the scripted one for that UAV each continued ``rollouts`` times on the same noise
    (common random numbers); ``offset``: the crash window's (``detour_pairs``)."""
    scale, flown, other = cfg["sac"]["reward_scale"], [], []
    with torch.random.fork_rng():
        for _, action, instead, returns in _pair_rollouts(cfg, behaviour, data, split, rollouts, "detour", offset):
            flown.append(float(np.mean(returns(action))) * scale)
            other.append(float(np.mean(returns(instead))) * scale)
    return metrics.detour(np.asarray(flown), np.asarray(other))


def exact_slope(
    cfg: Mapping, behaviour: Behaviour, data: Episodes, split: str, rollouts: int, offset: int = 0
) -> tuple[np.ndarray, np.ndarray]:
    """dQ^b_i/da_i, the behaviour's own Q's gradient in the crashing UAV's action at the flown one, at each pair of
    ``detour_pairs`` (P, act_dim), scaled as the critic's Q: central differences of ``rollouts`` continuations at
    a_i +- ``SLOPE_STEP`` per component (clipped to the action box), all on the same noise (common random numbers).
    Returned twice, from the even and the odd rollouts each, so that their agreement says how noisy it is.
    ``offset``: the crash window's (``detour_pairs``)."""
    scale, act_dim, halves = cfg["sac"]["reward_scale"], data.action.shape[-1], []
    with torch.random.fork_rng():
        for uav, flown, _, returns in _pair_rollouts(cfg, behaviour, data, split, rollouts, "slope", offset):
            pair = np.zeros((2, act_dim))
            for d in range(act_dim):
                high, low = flown.copy(), flown.copy()
                high[uav, d] = np.clip(flown[uav, d] + SLOPE_STEP, -1.0, 1.0)
                low[uav, d] = np.clip(flown[uav, d] - SLOPE_STEP, -1.0, 1.0)
                width = max(float(high[uav, d]) - float(low[uav, d]), 1e-6)
                difference = (returns(high) - returns(low)) * scale / width
                pair[:, d] = difference[0::2].mean(), difference[1::2].mean()
            halves.append(pair)
    halves = np.asarray(halves).reshape(-1, 2, act_dim)
    return halves[:, 0], halves[:, 1]


def _read_args(dataset: str, gradients: Mapping, offset: int, grid: int, values: Mapping) -> tuple:
    """``read_pairs``' arguments after the data for one dataset: its exact gradient, the window, the grid, its exact
    candidate values (None where not measured)."""
    return gradients.get(dataset), offset, grid, values.get(dataset)


def measure_trained(
    agent: SAC,
    name: str,
    cfg: Mapping,
    datasets: Mapping[str, tuple[Episodes, Episodes]],
    exact_gradients: Mapping[str, np.ndarray] = {},
    offset: int = 0,
    grid: int = 0,
    exact_values: Mapping[str, np.ndarray] = {},
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """A trained SAC critic as it left training (design ``name``), measured on each dataset's held-out episodes:
    (summary rows, read rows: detour, slope and, where the dataset's exact gradient is given, agreement with it,
    and with a ``grid`` side the argmax read, scored by the exact candidates' values where given; in the crash
    window ``offset`` steps early)."""
    rows, detours = [], []
    for dataset, (_, heldout) in datasets.items():
        key = {"critic": agent.variant, "design": name, "dataset": dataset}
        rows += _rows(key, _q_scores(agent, {"heldout": heldout}), 0, 0, 0.0)
        reads = _read_args(dataset, exact_gradients, offset, grid, exact_values)
        detours.append({**key, **critic_detour(agent, cfg, heldout, *reads)})
    return pd.DataFrame(rows), pd.DataFrame(detours, columns=READ_COLUMNS)


def measure_exact(
    cfg: Mapping,
    behaviour: Behaviour,
    dataset: str,
    heldout: Episodes,
    rollouts: int,
    offset: int = 0,
    grid: int = 0,
    split: str = "heldout",
) -> tuple[pd.DataFrame, pd.DataFrame, np.ndarray, np.ndarray | None, float]:
    """The reference ``exact_q`` (critic ``behaviour``): the behaviour's own Q by rollouts, measured on a dataset's
    held-out episodes: (summary rows, read rows, its gradient in the crashing UAV's action, with a ``grid`` side its
    value of every argmax candidate (``exact_candidates``, the halves' mean; else None), the seconds it took). Its
    read row's slope is the exact gradient's against the step to the scripted action, its agreement that of the even
    rollouts' gradient with the odd ones' (how far the estimate's own noise lets a critic agree with it), its argmax
    read ``metrics.exact_argmax_read`` (what a search over the candidates gains, chosen on one half of the rollouts
    and scored on the other, and how far the halves agree on their order). The read rows, the gradient and the
    candidates are the crash window's ``offset`` steps early (``detour_pairs``). ``split``: whose layouts the episodes
    were flown on (the held-out ones, or the training ones for a read where the critics were fitted)."""
    started = time.perf_counter()
    scores = {"heldout": metrics.measure(exact_q(cfg, behaviour, heldout, split, rollouts), heldout)}
    key = {"critic": "behaviour", "design": "exact_q", "dataset": dataset}
    even, odd = exact_slope(cfg, behaviour, heldout, split, rollouts, offset)
    gradient = (even + odd) / 2
    rows, uavs, instead = detour_pairs(cfg, heldout, offset)
    step = instead[np.arange(len(rows)), uavs] - heldout.action[rows, uavs]
    read = exact_detour(cfg, behaviour, heldout, split, rollouts, offset)
    read |= metrics.slope(gradient, step) | metrics.slope_agreement(even, odd)
    values = None
    if grid:
        even, odd = exact_candidates(cfg, behaviour, heldout, split, rollouts, grid, offset)
        pick, values = np.arange(len(rows)), (even + odd) / 2
        turns = _pair_candidates(heldout, rows, uavs, grid)[pick, :, uavs, TURN]
        read |= metrics.exact_argmax_read(even, odd, turns, instead[pick, uavs, TURN])
    seconds = time.perf_counter() - started
    summary = pd.DataFrame(_rows(key, scores, heldout.count, 0, seconds))
    return summary, pd.DataFrame([{**key, **read}], columns=READ_COLUMNS), gradient, values, seconds


def _monte_carlo_rows(cfg: Mapping, variant: str, dataset: str, splits: Mapping[str, Episodes], sizes: Sizes):
    """The summary rows of the Monte Carlo reference: ``variant``'s critic regressed on G of the training split."""
    started = time.perf_counter()
    mc = fit_monte_carlo(cfg, variant, splits["train"], sizes)
    seconds = time.perf_counter() - started
    key = {"critic": variant, "design": "monte_carlo", "dataset": dataset}
    return _rows(key, _q_scores(mc, splits), splits["train"].count, sizes.updates, seconds)


def _classifier_rows(
    cfg: Mapping, dataset: str, splits: Mapping[str, Episodes], sizes: Sizes, *reads
) -> tuple[list[dict], dict]:
    """The per-UAV crash classifier reference, fitted on the training split: (its summary rows, ranks only; its read
    row on the held-out split, its safety -p(crash) read as a critic's Q is by ``read_pairs`` with ``reads``
    (``_read_args``)): what the same inputs and data allow a score to see."""
    started = time.perf_counter()
    classifier = fit_classifier(cfg, splits["train"], sizes)
    seconds = time.perf_counter() - started
    scores = {
        split: metrics.measure(safety_score(classifier, data), data, ranks_only=True) for split, data in splits.items()
    }
    key = {"critic": "per_uav", "design": "classifier", "dataset": dataset}
    read = read_pairs(lambda o, a: -torch.sigmoid(classifier(o, a)), cfg, splits["heldout"], *reads)
    return _rows(key, scores, splits["train"].count, sizes.updates, seconds), key | read


def _branched(counterfactual: Episodes | None, episodes: int) -> Episodes | None:
    """The counterfactual transitions of the first ``episodes`` episodes (None where there are none)."""
    return None if counterfactual is None else counterfactual.first(episodes)


def run(
    cfg: Mapping,
    variants: list[str],
    designs: list[str],
    datasets: Mapping[str, tuple[Episodes, Episodes]],
    sizes: Sizes,
    data_sizes: list[int] = (),
    references: bool = True,
    progress: Callable[[str], None] = print,
    exact_gradients: Mapping[str, np.ndarray] = {},
    window_offset: int = 0,
    grid: int = 0,
    exact_values: Mapping[str, np.ndarray] = {},
    counterfactual: Mapping[str, Episodes] = {},
    policies: Mapping[str, SAC] = {},
) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """Every (critic, design, dataset) fitted and measured, with the references unless told not to; returns
    (summary, AUC against updates, held-out AUC against data, the held-out reads of each fitted critic and of the
    classifier reference: detour, slopes, argmax). Each dataset
    is (training episodes, held-out episodes); the first ``sizes.train_episodes`` training episodes are the fitted
    set, and ``data_sizes`` are the training episode counts at which each design is refitted for the data curve (at
    most the episodes there). Where ``exact_gradients`` holds a dataset's ``exact_slope``, each critic's slope there
    is also compared with it; the detour and the slopes are read in the crash window ``window_offset`` steps early,
    and with a ``grid`` side each critic's argmax over ``candidate_actions`` too, scored by ``exact_values`` (a
    dataset's ``exact_candidates``) where given. A dataset's ``counterfactual`` transitions (``counterfactuals``, of
    its training pool) are fitted on beside the episodes they branch from; the references fit the flown ones only.
    ``policies``: the trained agent that flew each such dataset, for the designs with ``policy_target``."""
    summary, by_updates, by_data, detours = [], [], [], []
    once = dataclasses.replace(sizes, curve_every=sizes.updates)
    for dataset, (pool, heldout) in datasets.items():
        train = pool.first(sizes.train_episodes)
        splits = {"train": train, "heldout": heldout}
        for variant in variants:
            for design in designs:
                key = {"critic": variant, "design": design, "dataset": dataset}
                started = time.perf_counter()
                branched = _branched(counterfactual.get(dataset), sizes.train_episodes)
                fit = functools.partial(fit_td, cfg, variant, design, policy=policies.get(dataset))
                agent, curve = fit(train, heldout, sizes, counterfactual=branched)
                seconds = time.perf_counter() - started
                summary += _rows(key, _at_end(curve), train.count, sizes.updates, seconds)
                reads = _read_args(dataset, exact_gradients, window_offset, grid, exact_values)
                read = critic_detour(agent, cfg, heldout, *reads)
                detours.append({**key, **read})
                by_updates += [{**key, **point} for point in curve]
                progress(f"{dataset} {variant} {design}: held-out {metrics.describe(curve[-1])} ({seconds:.0f} s)")
                for episodes in data_sizes:
                    subset = pool.first(episodes)
                    branched = _branched(counterfactual.get(dataset), episodes)
                    _, points = fit(subset, heldout, once, counterfactual=branched)
                    by_data.append({**key, "episodes": subset.count, **_at_end(points)["heldout"]})
            if references:
                summary += _monte_carlo_rows(cfg, variant, dataset, splits, sizes)
        if references:
            reads = _read_args(dataset, exact_gradients, window_offset, grid, exact_values)
            rows, read = _classifier_rows(cfg, dataset, splits, sizes, *reads)
            summary, detours = summary + rows, [*detours, read]
    detour_table = pd.DataFrame(detours, columns=READ_COLUMNS)
    return pd.DataFrame(summary), pd.DataFrame(by_updates), pd.DataFrame(by_data), detour_table
