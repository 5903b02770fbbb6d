"""Soft Actor-Critic with a twin critic, per the paper's Algorithm 1 (§3.4) and §4.1.

Critic target: y_i = reward_scale * r + gamma * (1 - d) * (min_k Q'_k(o', a')_i - alpha * log pi(a'_i | o'_i)),
with a' ~ pi(o') for every agent; critic loss 1/2 [MSE(Q_1, y) + MSE(Q_2, y)]; actor loss
mean_i(alpha * log pi(a_i | o_i) - min_k Q_k(o, a)_i) with every agent's action resampled; Polyak
averaging of the target critic with rate tau. alpha is fixed. d is termination only: a truncated
(step-limit) transition bootstraps.

Departures from the paper, each off by default (paper/spec.yaml lists them): ``n_step`` > 1 (the target sums the
n discounted rewards and bootstraps with gamma^k, k <= n, the steps the transition spans); ``alpha: auto`` (alpha
learned towards the target entropy -act_dim, starting at the paper's 0.2); ``critic_layer_norm`` (see
critics.py); ``demonstration_bc`` > 0 (the actor loss adds that weight times MSE(tanh(mean(o_d)), a_d) on a batch
of the scripted controller's demonstrations, as SAC/DDPG from demonstrations do: Nair et al. 2018), with two
departures of its own: ``demonstration_bc_until`` (the weight falls linearly to 0 at that episode, so the final
policy is SAC's own; with ``demonstration_bc_from`` the weight is held until that episode and falls from there; the
trainer passes the weight of each step) and ``demonstration_bc_q_filter`` (Nair et al.'s Q filter: agent i's
demonstrated action is cloned only where min_k Q_k(o_d, a_d)_i > min_k Q_k(o_d, pi(o_d))_i, so the critic decides
when to imitate). ``demonstration_share`` (RLPD's symmetric sampling) is the trainer's. ``mc_return_bound`` (MCAC,
Wilcox et al. 2022): y_i = max(y_i, G_i), G_i the realised scaled, discounted return that followed the transition
in its (terminated) episode, so a path the replay shows to succeed is never rated below what it earned.
``demonstration_conservative`` (CQL's gap, Kumar et al. 2020, on the demonstrated states only, as in CQL/Cal-QL
fine-tuning from offline data): the critic loss adds that weight times mean_k,i(Q_k(o_d, a~pi(o_d))_i -
Q_k(o_d, a_d)_i), so the critic rates the demonstrated action above the policy's own there and the actor, which
follows the critic alone once the cloning weight is 0, is pulled back to the demonstrations by the critic. And one
assumption the paper leaves open, ``actor_gradient``: ``all`` differentiates Q_i through
every agent's resampled action, ``own`` through a_i only (MADDPG/MAAC style). One control, not part of any method:
``critic_free_actor`` drops the actor loss's Q term and the candidate pull with it (the critic still trains), so
that held-out success with the term minus without measures what the critic teaches.

Critic designs, departures screened on the critic bench (``replication.checks.critic_bench``), each off by default
and alike for both critics: ``critic_input: factored`` (the baseline's own (o_i, a_i) apart from the others', as the
attention critic has it by construction; critics.py); ``critic_terminal_share`` (that share of each critic batch
drawn from terminal transitions; replay.py); ``collision_critic`` and ``completion_critic`` (the return split by
term: probability critics of agent i's collision and of its reaching the target beside the task critic, Q their
weighted sum, still the return of the paper's reward; event_critics.py); ``critic_mirror`` (each critic batch row
reflected by one of the world's exact symmetries or left as it is, uniformly; world/symmetry.py);
``critic_weight_decay`` (AdamW's decoupled decay on the critic, Loshchilov and Hutter 2019); ``critic_value_bins``
(Q a histogram fitted by HL-Gauss's cross-entropy, Farebrother et al. 2024; ``ValueHistogram``);
``critic_ensemble`` (REDQ, Chen et al. 2021: K critics in place of the twin, each fitted to one target, the minimum
over a random pair of the K target critics, and Q read as the K critics' mean); ``critic_dropout`` (dropout on the
critic's hidden layers, before its LayerNorm where there is one: DroQ, Hiraoka et al. 2022); ``critic_hidden_sizes``
(the critics' layers apart from the actor's, which ``hidden_sizes`` sizes with them in the paper).

One actor design, a departure screened with the bench's argmax read: ``actor_candidates`` (K uniform draws of each
agent's own action rated by Q; the policy's mean pulled toward the best where it beats the mean; ``candidate_pull``).
"""

from __future__ import annotations

import contextlib
import copy
import dataclasses
import functools
import math
from collections.abc import Iterator, Mapping

import numpy as np
import torch
from torch.nn import functional as F

from replication.errors import ConfigError
from replication.learn import event_critics
from replication.learn.actor import Actor
from replication.learn.critics import N_TWINS, attention_entropy, make_critic


@dataclasses.dataclass(frozen=True)
class SACParams:
    """The learner's hyperparameters (config ``sac`` section)."""

    batch_size: int = 128
    gamma: float = 0.98
    tau: float = 0.01
    hidden_sizes: tuple[int, ...] = (256, 256)
    actor_lr: float = 3e-4
    critic_lr: float = 3e-4
    alpha: float | str = 0.2  # a number, or "auto" (a departure: learned)
    reward_scale: float = 0.25
    attention_heads: int = 2
    n_step: int = 1
    critic_layer_norm: bool = False
    actor_gradient: str = "all"  # "all" or "own"
    demonstration_bc: float = 0.0  # weight of the behaviour-cloning term on demonstrations (a departure; paper: 0)
    demonstration_bc_until: int = 0  # episode at which that weight has fallen linearly to 0; 0: it stays constant
    demonstration_bc_from: int = 0  # episode at which that fall begins (the weight is held until then)
    demonstration_bc_q_filter: bool = False  # clone only where the critic rates the demonstrated action higher
    demonstration_share: float = 0.0  # share of every update batch drawn from the demonstrations' own buffer
    mc_return_bound: bool = False  # the critic's target is at least the realised return (MCAC)
    demonstration_conservative: float = 0.0  # weight of CQL's gap Q(o_d, pi) - Q(o_d, a_d) in the critic loss
    critic_free_actor: bool = False  # a control: the actor loss without its Q term (what does the critic add?)
    critic_input: str = "joint"  # "joint" (the paper's baseline: one MLP on every row) or "factored" (own apart)
    critic_terminal_share: float = 0.0  # share of each critic batch drawn from terminal transitions (0: uniform)
    collision_critic: str = "none"  # "none", or a collision-risk critic beside the task critic: "critic" or "own"
    completion_critic: str = "none"  # "none", or a critic of reaching the target: "critic" or "own"
    critic_mirror: bool = False  # critic batches augmented by the world's exact mirror symmetries
    critic_weight_decay: float = 0.0  # AdamW's decoupled weight decay on the critic (0: the paper's Adam)
    critic_value_bins: int = 0  # 0: Q regressed by MSE (the paper's); > 0: a histogram fitted by HL-Gauss
    critic_value_min: float = -10.0  # the histogram's support, in the TD target's scaled units
    critic_value_max: float = 30.0
    critic_ensemble: int = 0  # 0: the paper's twin; K >= 3: REDQ's ensemble of K critics
    critic_dropout: float = 0.0  # dropout rate on the critic's hidden layers (0: none, the paper's)
    critic_hidden_sizes: tuple[int, ...] | None = None  # the critic's own layers (None: hidden_sizes, the actor's)
    actor_candidates: int = 0  # 0: the actor follows Q's gradient alone; K > 0: also the best of K drawn actions
    actor_candidate_weight: float = 1.0  # weight of that pull (read only with actor_candidates > 0)

    @classmethod
    def from_config(cls, sac_cfg: Mapping) -> SACParams:
        names = {f.name for f in dataclasses.fields(cls)}
        values = {k: v for k, v in sac_cfg.items() if k in names}
        values["hidden_sizes"] = tuple(values.get("hidden_sizes", cls.hidden_sizes))
        if values.get("critic_hidden_sizes") is not None:
            values["critic_hidden_sizes"] = tuple(values["critic_hidden_sizes"])
        return cls(**values)


def _adam(params, lr: float, weight_decay: float = 0.0) -> torch.optim.Optimizer:
    """Adam (the paper's), or with ``weight_decay`` > 0 AdamW's decoupled decay."""
    if weight_decay:
        return torch.optim.AdamW(params, lr=lr, weight_decay=weight_decay, fused=True)
    return torch.optim.Adam(params, lr=lr, fused=True)


def _stacked_mirrors(mirrors) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """The identity and each symmetry stacked: obs offsets and signs (K+1, obs_dim), action signs (K+1, act_dim)."""
    offsets, signs, turns = (torch.as_tensor(np.stack(parts)) for parts in zip(*mirrors, strict=True))
    return (
        torch.cat((torch.zeros_like(offsets[:1]), offsets)),
        torch.cat((torch.ones_like(signs[:1]), signs)),
        torch.cat((torch.ones_like(turns[:1]), turns)),
    )


class ValueHistogram:
    """Q as a histogram over ``critic_value_bins`` equal bins from ``critic_value_min`` to ``critic_value_max``,
    fitted by cross-entropy to the TD target spread as a Gaussian over the bins (HL-Gauss, Farebrother et al. 2024,
    "Stop Regressing"; sigma 0.75 bin widths, as there): a classification loss, so that a rare terminal row is not
    averaged down by the MSE."""

    def __init__(self, params: SACParams):
        low, high, bins = params.critic_value_min, params.critic_value_max, params.critic_value_bins
        if bins < 2 or not low < high:
            raise ConfigError(
                f"sac.critic_value_bins, critic_value_min, critic_value_max: got {bins}, {low}, {high}; expected at "
                "least 2 bins, and min < max"
            )
        self.edges = torch.linspace(low, high, bins + 1)
        self.centres = (self.edges[:-1] + self.edges[1:]) / 2
        self.sigma = 0.75 * (high - low) / bins
        self.clip = (self.edges[0].item(), self.edges[-1].item())  # targets outside the support go to its ends

    def mean(self, logits: torch.Tensor) -> torch.Tensor:
        """The histogram's expected value: (..., bins) logits -> (...)."""
        return torch.softmax(logits, dim=-1) @ self.centres

    def loss(self, logits: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
        """Mean over twins, batch and agents of the cross-entropy to the target's Gaussian histogram (target clipped
        into the range)."""
        y = target.clamp(*self.clip)[..., None]
        cdf = torch.special.ndtr((self.edges - y) / self.sigma)  # (B, N, bins + 1)
        probs = cdf[..., 1:] - cdf[..., :-1]
        probs = probs / probs.sum(dim=-1, keepdim=True)
        return -(probs * torch.log_softmax(logits, dim=-1)).sum(dim=-1).mean()


AUTO_ALPHA = "auto"
INITIAL_ALPHA = 0.2  # where a learned alpha starts: the paper's fixed value


class SAC:
    """Actor, twin critic, target critic and their optimisers, with one-step update methods.

    ``event_rewards`` (with ``collision_critic`` or ``completion_critic``): what each event adds to an agent's r_i,
    unscaled, by event name (``event_critics.EVENTS``); ``mirrors`` (with ``critic_mirror``): the env's symmetries
    (``replication.world.symmetry.Mirror``).
    """

    def __init__(
        self,
        variant: str,
        n_agents: int,
        obs_dim: int,
        act_dim: int,
        params: SACParams,
        event_rewards: Mapping[str, float] | None = None,
        mirrors: list | None = None,
    ):
        self.variant, self.params = variant, params
        self.shape = {"n_agents": n_agents, "obs_dim": obs_dim, "act_dim": act_dim}
        self.actor = Actor(obs_dim, act_dim, list(params.hidden_sizes))
        critic_hidden = list(params.critic_hidden_sizes or params.hidden_sizes)
        factored = params.critic_input == "factored"
        layout = (params.attention_heads, params.critic_layer_norm, factored)
        build = (variant, n_agents, obs_dim, act_dim, critic_hidden, *layout)
        self.members = params.critic_ensemble or N_TWINS
        if params.critic_ensemble and not params.critic_ensemble >= 3:
            raise ConfigError(f"sac.critic_ensemble: got {params.critic_ensemble}, expected 0 (the twin) or at least 3")
        if not 0.0 <= params.critic_dropout < 1.0:
            raise ConfigError(f"sac.critic_dropout: got {params.critic_dropout}, expected a rate in [0, 1)")
        widened = {"members": self.members, "dropout": params.critic_dropout}
        self.critic = make_critic(*build, value_bins=params.critic_value_bins, **widened)
        self.value_histogram = ValueHistogram(params) if params.critic_value_bins else None
        self.target_critic = copy.deepcopy(self.critic).requires_grad_(False)
        self.events = event_critics.build(params, build, event_rewards)
        if self.events and (params.critic_ensemble or params.critic_dropout):
            raise ConfigError(
                "sac.critic_ensemble, sac.critic_dropout: got "
                f"{params.critic_ensemble}, {params.critic_dropout} beside an event critic; expected 0 and 0 there "
                "(the event critics are twins without dropout)"
            )
        trained = list(self.critic.parameters()) + [p for e in self.events for p in e.critic.parameters()]
        if params.critic_mirror and not mirrors:
            raise ConfigError("sac.critic_mirror: got true, but this env declares no mirror symmetries")
        self.mirror_maps = _stacked_mirrors(mirrors) if params.critic_mirror else None
        self.cloned_share = math.nan  # share of demonstrated rows the Q filter kept in the last actor step
        self.bound_share = math.nan  # share of target entries the realised return raised in the last critic step
        self.demonstration_gap = math.nan  # mean Q(o_d, a_d) - Q(o_d, pi(o_d)) in the last critic step
        self.candidate_share = math.nan  # share of agents' rows whose best drawn action beat the mean, last actor step
        self._critic_params = trained
        self._target_params = list(self.target_critic.parameters())
        self._target_params += [p for e in self.events for p in e.target.parameters()]
        self.learns_alpha = params.alpha == AUTO_ALPHA
        if self.learns_alpha:
            self.target_entropy = -float(act_dim)
            self.log_alpha = torch.tensor(math.log(INITIAL_ALPHA), requires_grad=True)
        if params.actor_candidates < 0 or params.actor_candidate_weight < 0:
            raise ConfigError(
                "sac.actor_candidates, sac.actor_candidate_weight: got "
                f"{params.actor_candidates}, {params.actor_candidate_weight}, expected a count >= 0 and a weight >= 0"
            )
        if params.actor_gradient == "own":
            self._own_slot = torch.eye(n_agents, dtype=torch.bool)[None, :, :, None]  # (1, copy i, agent j, 1)

    # The optimisers are built on first use: an agent loaded to act or to be read never builds one, and building
    # one imports torch._dynamo (about 2 CPU s a process). Building one touches no parameter and no random state.
    @functools.cached_property
    def actor_optimizer(self) -> torch.optim.Optimizer:
        return _adam(self.actor.parameters(), self.params.actor_lr)

    @functools.cached_property
    def critic_optimizer(self) -> torch.optim.Optimizer:
        return _adam(self._critic_params, self.params.critic_lr, self.params.critic_weight_decay)

    @functools.cached_property
    def alpha_optimizer(self) -> torch.optim.Optimizer:
        return torch.optim.Adam([self.log_alpha], lr=self.params.actor_lr)

    @property
    def alpha(self) -> float:
        """The entropy coefficient: the paper's fixed value, or the learned one."""
        return self.log_alpha.detach().exp().item() if self.learns_alpha else self.params.alpha

    @torch.no_grad()
    def act(self, obs: torch.Tensor, deterministic: bool = False) -> torch.Tensor:
        """Actions (N, act_dim) for observations (N, obs_dim)."""
        return self.actor.deterministic(obs) if deterministic else self.actor.sample(obs)[0]

    @torch.no_grad()
    def act_before_squash(self, obs: torch.Tensor) -> torch.Tensor:
        """A sample of the policy's Gaussian before the tanh (N, act_dim): noise added to it stays in (-1, 1)."""
        return self.actor.sample_before_squash(obs)

    def q(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        """The twin Q (2, B, N) that acts and is read (K, B, N with an ensemble): the critic's, or with event critics
        the task critic's plus each event's value times its probability."""
        q = self._values(self.critic(obs, action)[0])
        for event in self.events:
            q = q + event.value * torch.sigmoid(event.logits(obs, action))
        return q

    @contextlib.contextmanager
    def evaluating(self) -> Iterator[None]:
        """The critic read as it stands, without dropout (nothing changes for a critic without it), and put back in
        training mode after: how the critic bench and the episode analyses read Q."""
        self.critic.eval()
        try:
            yield
        finally:
            self.critic.train()

    def read(self, q: torch.Tensor) -> torch.Tensor:
        """The one Q (B, N) the actor follows, from every critic's (K, B, N): the twins' minimum (the paper's), or
        an ensemble's mean (REDQ)."""
        return q.mean(dim=0) if self.params.critic_ensemble else q.min(dim=0).values

    @torch.no_grad()
    def td_target(
        self, reward, next_obs, terminated, discount=None, next_action=None, next_log_prob=None
    ) -> torch.Tensor:
        """y (B, N) for every agent: its reward (the team's, or its own), scaled, plus the discounted soft value.

        ``discount`` (B,): gamma^k of n-step transitions (k the steps each spans); None: one step, gamma.
        ``next_action`` (B, N, act_dim): a' given (the policy's, sampled by the caller with ``next_log_prob``; or a
        fixed behaviour's, the critic bench's policy evaluation, with no entropy term); None: a' ~ pi(o').
        """
        p = self.params
        if next_action is None:
            next_action, next_log_prob = self.actor.sample(next_obs)
        target_q = self._values(self.target_critic(next_obs, next_action)[0])
        if p.critic_ensemble:  # REDQ: the minimum over a pair of the K drawn afresh for each update
            target_q = target_q[torch.randperm(self.members)[:N_TWINS]]
        soft_value = target_q.min(dim=0).values  # (B, N)
        if next_log_prob is not None:
            soft_value = soft_value - self.alpha * next_log_prob
        reward = reward if reward.dim() == 2 else reward[:, None]  # (B, N) per agent, or the team's (B,)
        bootstrap = p.gamma if discount is None else discount[:, None]
        return p.reward_scale * reward + bootstrap * (1.0 - terminated)[:, None] * soft_value

    def _mirrored(self, obs, action, next_obs, next_action):
        """Each batch row reflected by one of the world's symmetries or left as it is, drawn uniformly."""
        obs_offset, obs_sign, act_sign = self.mirror_maps
        pick = torch.randint(len(obs_sign), (len(obs),))
        offset, sign, turn = obs_offset[pick, None], obs_sign[pick, None], act_sign[pick, None]
        reflect = (offset + sign * obs, turn * action, offset + sign * next_obs)
        return (*reflect, None if next_action is None else turn * next_action)

    def update_critic(
        self,
        obs,
        action,
        reward,
        next_obs,
        terminated,
        discount=None,
        return_bound=None,
        demonstration=None,
        collided=None,
        reached=None,
        next_action=None,
    ) -> tuple[float, float | None, float]:
        """One gradient step on the twin critic; returns (loss, attention entropy or None, mean Q of the batch).

        ``return_bound`` (B,) or (B, N), with ``mc_return_bound``: each transition's realised return (-inf where
        unknown), a floor under the target. ``demonstration`` (observations, the expert's actions there), with
        ``demonstration_conservative``: the states and actions of the conservative gap. ``collided`` and ``reached``
        (B, N), with the event critics: which agents collided or reached the target in each transition.
        ``next_action``: a fixed behaviour's a' (the critic bench's policy evaluation: no entropy term), in place of
        a' ~ pi(o').
        """
        if self.mirror_maps is not None:
            obs, action, next_obs, next_action = self._mirrored(obs, action, next_obs, next_action)
        next_log_prob, flags = None, {"collided": collided, "reached": reached}
        if self.events:
            if next_action is None:  # one a' for the task and the event targets
                with torch.no_grad():
                    next_action, next_log_prob = self.actor.sample(next_obs)
            reward = reward if reward.dim() == 2 else reward[:, None]
            for event in self.events:  # the task critic's reward: r_i without the events' terms
                reward = reward - event.reward * flags[event.field]
        y = self.td_target(reward, next_obs, terminated, discount, next_action, next_log_prob)
        if return_bound is not None:
            floor = return_bound if return_bound.dim() == 2 else return_bound[:, None]
            self.bound_share = float((floor > y).float().mean())
            y = torch.maximum(y, floor)
        q, weights = self.critic(obs, action, need_weights=True)
        if self.value_histogram is None and self.params.critic_ensemble:  # the mean of the K critics' MSEs
            loss = F.mse_loss(q, y.expand_as(q))
        elif self.value_histogram is None:
            loss = 0.5 * (F.mse_loss(q[0], y) + F.mse_loss(q[1], y))
        else:
            loss, q = self.value_histogram.loss(q, y), self._values(q)
        if self.events:
            bootstrap = (self.params.gamma if discount is None else discount[:, None]) * (1.0 - terminated)[:, None]
        for event in self.events:
            event_loss, event_q = event.loss(obs, action, flags[event.field], next_obs, next_action, bootstrap)
            loss, q = loss + event_loss, q + event_q
        if demonstration is not None:
            loss = loss + self.params.demonstration_conservative * self.conservative_gap(*demonstration)
        self.critic_optimizer.zero_grad(set_to_none=True)
        loss.backward()
        self.critic_optimizer.step()
        entropy = None if weights is None else float(attention_entropy(weights))
        return loss.item(), entropy, q.detach().mean().item()

    def _values(self, raw: torch.Tensor) -> torch.Tensor:
        """Q (2, B, N) from what the critic returns: its values, or its histogram's mean."""
        return raw if self.value_histogram is None else self.value_histogram.mean(raw)

    def conservative_gap(self, demo_obs: torch.Tensor, demo_action: torch.Tensor) -> torch.Tensor:
        """mean_k,i(Q_k(o_d, a)_i - Q_k(o_d, a_d)_i), a ~ pi(o_d) resampled for every agent (no actor gradient):
        minimised, it lowers Q of the policy's actions and raises Q of the demonstrated ones on those states."""
        with torch.no_grad():
            policy_action, _ = self.actor.sample(demo_obs)
        gap = (self.q(demo_obs, policy_action) - self.q(demo_obs, demo_action)).mean()
        self.demonstration_gap = -gap.item()
        return gap

    def policy_q(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        """Q (2, B, N) of the actor loss: through every agent's action (``all``) or agent i's own only (``own``)."""
        if self.params.actor_gradient != "own":
            return self.q(obs, action)
        batch, n = obs.shape[:2]
        # Copy i of the joint action carries agent i's action with its gradient and the others' detached.
        joint = torch.where(self._own_slot, action[:, None], action.detach()[:, None])  # (B, copy, agent, act)
        copies = obs[:, None].expand(batch, n, *obs.shape[1:]).reshape(batch * n, *obs.shape[1:])
        q = self.q(copies, joint.reshape(batch * n, n, -1)).view(-1, batch, n, n)
        return q.diagonal(dim1=2, dim2=3)  # Q_i from copy i

    def bc_weight(self, episode: int) -> float:
        """The behaviour-cloning weight after ``episode`` episodes: constant, or held to ``demonstration_bc_from``
        and then falling linearly to 0 at ``demonstration_bc_until``."""
        p = self.params
        start = p.demonstration_bc_from
        if not p.demonstration_bc_until or episode <= start:
            return p.demonstration_bc
        return p.demonstration_bc * max(0.0, 1.0 - (episode - start) / (p.demonstration_bc_until - start))

    def cloning_loss(self, demo_obs: torch.Tensor, demo_action: torch.Tensor) -> torch.Tensor:
        """MSE(tanh(mean(o_d)), a_d); with the Q filter, each agent's row counts only where the critic prefers a_d.

        The filtered loss keeps the unfiltered denominator, so it equals the MSE when every row is kept.
        """
        policy_action = self.actor.deterministic(demo_obs)
        if not self.params.demonstration_bc_q_filter:
            return F.mse_loss(policy_action, demo_action)
        squared = (policy_action - demo_action).square()
        with torch.no_grad():
            q_demo = self.read(self.q(demo_obs, demo_action))  # (B, N)
            q_policy = self.read(self.q(demo_obs, policy_action.detach()))
            keep = (q_demo > q_policy).to(squared.dtype)
        self.cloned_share = float(keep.mean())
        return (squared * keep[..., None]).mean()

    @property
    def pulls_candidates(self) -> bool:
        """Whether the actor loss carries the candidate pull: with ``actor_candidates``, but not in the critic-free
        control, where nothing of the critic reaches the actor."""
        return bool(self.params.actor_candidates) and not self.params.critic_free_actor

    def candidate_pull(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        """The candidate search's term: per row and agent i, ``actor_candidates`` uniform draws of a_i on the action
        box (the others' as sampled in ``action``) rated by the frozen Q_i; where the best beats Q_i of the policy's
        mean action, MSE of that mean to it (every row in the denominator, as the Q filter's). Gradient steps find
        a local slope only; the search finds the jump the critic bench's argmax read measures before a crash."""
        batch, n, act_dim = action.shape
        k = self.params.actor_candidates
        mean_action = self.actor.deterministic(obs)
        with torch.no_grad():
            draws = torch.rand(batch, n, k, act_dim) * 2 - 1  # (B, agent i, draw, act)
            own = torch.cat([draws, mean_action.detach()[:, :, None]], dim=2)  # the mean last: (B, i, K + 1, act)
            slot = torch.eye(n, dtype=torch.bool)[None, :, None, :, None]  # (1, copy i, 1, agent j, 1)
            joint = torch.where(slot, own[:, :, :, None], action.detach()[:, None, None])  # (B, i, K + 1, j, act)
            rows = obs[:, None, None].expand(batch, n, k + 1, *obs.shape[1:]).reshape(-1, *obs.shape[1:])
            q = self.read(self.q(rows, joint.reshape(-1, n, act_dim))).view(batch, n, k + 1, n)
            q_own = q.diagonal(dim1=1, dim2=3)  # (B, K + 1, i): Q_i with agent i's candidate in copy i
            best_q, best = q_own[:, :k].max(dim=1)  # (B, i)
            keep = (best_q > q_own[:, k]).to(action.dtype)
            target = draws.gather(2, best[:, :, None, None].expand(batch, n, 1, act_dim)).squeeze(2)
        self.candidate_share = float(keep.mean())
        return ((mean_action - target).square() * keep[..., None]).mean()

    def update_actor(
        self, obs, demonstration: tuple[torch.Tensor, torch.Tensor] | None = None, bc_weight: float | None = None
    ) -> tuple[float, float]:
        """One gradient step on the actor through the (frozen) critic; returns (loss, mean log-probability).

        ``demonstration`` (observations (B, N, obs_dim), the expert's actions there): the loss adds the
        behaviour-cloning term on them, weighted by ``bc_weight`` (default: ``demonstration_bc``); with
        ``actor_candidates``, the candidate pull weighted by ``actor_candidate_weight``. With a learned alpha, one
        step on log alpha follows, towards the target entropy.
        """
        critics = [self.critic, *(e.critic for e in self.events)]
        for critic in critics:  # no weight gradients for the critics in this pass
            critic.requires_grad_(False)
        try:
            action, log_prob = self.actor.sample(obs)
            if self.params.critic_free_actor:  # the control: nothing of the critic reaches the actor
                loss = (self.alpha * log_prob).mean()
            else:
                loss = (self.alpha * log_prob - self.read(self.policy_q(obs, action))).mean()
            if self.pulls_candidates:
                loss = loss + self.params.actor_candidate_weight * self.candidate_pull(obs, action)
            if demonstration is not None:
                weight = self.params.demonstration_bc if bc_weight is None else bc_weight
                loss = loss + weight * self.cloning_loss(*demonstration)
            self.actor_optimizer.zero_grad(set_to_none=True)
            loss.backward()
            self.actor_optimizer.step()
        finally:
            for critic in critics:
                critic.requires_grad_(True)
        if self.learns_alpha:
            alpha_loss = -(self.log_alpha.exp() * (log_prob.detach() + self.target_entropy)).mean()
            self.alpha_optimizer.zero_grad(set_to_none=True)
            alpha_loss.backward()
            self.alpha_optimizer.step()
        return loss.item(), log_prob.detach().mean().item()

    @torch.no_grad()
    def update_target(self) -> None:
        """Polyak averaging: target <- (1 - tau) target + tau online."""
        torch._foreach_lerp_(self._target_params, self._critic_params, self.params.tau)

    # ------------------------------------------------------------------ persistence
    def state_dict(self) -> dict:
        return {
            "actor": self.actor.state_dict(),
            "critic": self.critic.state_dict(),
            "target_critic": self.target_critic.state_dict(),
            **{f"{e.name}_critic": e.critic.state_dict() for e in self.events},
            **{f"target_{e.name}_critic": e.target.state_dict() for e in self.events},
            "actor_optimizer": self.actor_optimizer.state_dict(),
            "critic_optimizer": self.critic_optimizer.state_dict(),
            **(
                {"log_alpha": self.log_alpha.detach(), "alpha_optimizer": self.alpha_optimizer.state_dict()}
                if self.learns_alpha
                else {}
            ),
        }

    def load_state_dict(self, state: dict) -> None:
        self.actor.load_state_dict(state["actor"])
        self.critic.load_state_dict(state["critic"])
        self.target_critic.load_state_dict(state["target_critic"])
        for event in self.events:
            event.critic.load_state_dict(state[f"{event.name}_critic"])
            event.target.load_state_dict(state[f"target_{event.name}_critic"])
        self.actor_optimizer.load_state_dict(state["actor_optimizer"])
        self.critic_optimizer.load_state_dict(state["critic_optimizer"])
        if self.learns_alpha:
            with torch.no_grad():
                self.log_alpha.copy_(state["log_alpha"])
            self.alpha_optimizer.load_state_dict(state["alpha_optimizer"])
