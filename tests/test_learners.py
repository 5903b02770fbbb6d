"""The networks and the SAC update: shapes, symmetry, the TD target, Polyak averaging, learning Pendulum."""

import math

import gymnasium as gym
import pytest
import torch
from torch.utils._python_dispatch import TorchDispatchMode

from replication import config
from replication.learn import train
from replication.learn.actor import Actor
from replication.learn.critics import AttentionCritic, BaselineCritic, attention_entropy
from replication.learn.sac import SAC, SACParams
from replication.world.wrappers import AgentAxis

N, OBS, ACT, B = 3, 7, 2, 5
SMALL = SACParams(batch_size=B, hidden_sizes=(16, 16), attention_heads=2)


@pytest.fixture(autouse=True)
def _seed():
    torch.manual_seed(0)


def make_critic(variant):
    if variant == "attention":
        return AttentionCritic(N, OBS, ACT, [16, 16], heads=2)
    return BaselineCritic(N, OBS, ACT, [16, 16])


@pytest.mark.parametrize("variant", ["attention", "baseline"])
def test_critic_shapes_and_agent_symmetry(variant):
    critic = make_critic(variant)
    obs, act = torch.randn(B, N, OBS), torch.rand(B, N, ACT) * 2 - 1
    q, _ = critic(obs, act)
    assert q.shape == (2, B, N)
    # Relabelling the agents relabels their Q values: weights are shared, order is cyclic.
    perm = torch.tensor([1, 2, 0])
    q_perm, _ = critic(obs[:, perm], act[:, perm])
    torch.testing.assert_close(q_perm, q[:, :, perm], rtol=1e-5, atol=1e-5)
    # The two twins are different networks.
    assert not torch.allclose(q[0], q[1])


@pytest.mark.parametrize("variant", ["attention", "baseline"])
def test_critic_sees_the_other_agents_actions(variant):
    critic = make_critic(variant)
    obs, act = torch.randn(B, N, OBS), torch.rand(B, N, ACT) * 2 - 1
    q, _ = critic(obs, act)
    other = act.clone()
    other[:, 2] = -other[:, 2]
    q_other, _ = critic(obs, other)
    assert not torch.allclose(q[:, :, 0], q_other[:, :, 0]), "Q of agent 0 must depend on agent 2's action"


def test_attention_weights_are_a_distribution_over_the_others():
    critic = make_critic("attention")
    q, weights = critic(torch.randn(B, N, OBS), torch.rand(B, N, ACT), need_weights=True)
    assert weights.shape == (2, B, 2, N, N)
    torch.testing.assert_close(weights.sum(-1), torch.ones(2, B, 2, N))
    assert torch.all(weights.diagonal(dim1=-2, dim2=-1) == 0)
    assert 0 < float(attention_entropy(weights)) <= math.log(N - 1) + 1e-6
    _, none = make_critic("baseline")(torch.randn(B, N, OBS), torch.rand(B, N, ACT), need_weights=True)
    assert none is None


def test_attention_output_matches_an_explicit_softmax_attention():
    critic = make_critic("attention")
    obs, act = torch.randn(B, N, OBS), torch.rand(B, N, ACT)
    q, weights = critic(obs, act, need_weights=True)
    # Recompute by hand from the layers, twin by twin, agent by agent.
    joint = torch.cat((obs, act), -1).reshape(1, B * N, -1).expand(2, -1, -1)
    e = torch.relu(critic.encoder(joint))
    qs, ks, vs = critic.query(e), critic.key(e), torch.relu(critic.value(e))
    d = critic.head_dim
    for t in range(2):
        for b in range(B):
            for i in range(N):
                heads = []
                for h in range(2):
                    sl = slice(h * d, (h + 1) * d)
                    qi = qs[t, b * N + i, sl]
                    others = [j for j in range(N) if j != i]
                    scores = torch.stack([qi @ ks[t, b * N + j, sl] / math.sqrt(d) for j in others])
                    w = torch.softmax(scores, 0)
                    torch.testing.assert_close(weights[t, b, h, i, others], w, rtol=1e-5, atol=1e-6)
                    heads.append(sum(w[k] * vs[t, b * N + j, sl] for k, j in enumerate(others)))
                merged = critic.merge_own.weight[t].T @ e[t, b * N + i] + critic.merge_own.bias[t, 0]
                merged = torch.relu(merged + critic.merge_attended[t].T @ torch.cat(heads))
                expected = critic.out.weight[t].T @ merged + critic.out.bias[t, 0]
                torch.testing.assert_close(q[t, b, i], expected[0], rtol=1e-4, atol=1e-5)


class _OpNames(TorchDispatchMode):
    """Collects the names of the aten ops dispatched inside the block."""

    def __init__(self):
        super().__init__()
        self.names: set[str] = set()

    def __torch_dispatch__(self, func, types, args=(), kwargs=None):
        self.names.add(func.__name__.split(".")[0])
        return func(*args, **(kwargs or {}))


def test_attention_runs_on_the_fused_sdpa_kernel_forward_and_backward():
    """The 4-d strided call takes SDPA's fused CPU kernel; a change that falls back to its unfused math
    path (about 2 ms slower per update at paper sizes) would still give right answers, so check it here."""
    critic = make_critic("attention")
    act = torch.rand(B, N, ACT, requires_grad=True)
    ops = _OpNames()
    with ops:
        q, _ = critic(torch.randn(B, N, OBS), act)
        q.sum().backward()
    assert {"_scaled_dot_product_flash_attention_for_cpu", "_scaled_dot_product_flash_attention_for_cpu_backward"} <= (
        ops.names
    )


@pytest.mark.parametrize("variant", ["attention", "baseline"])
def test_single_agent_critics_work(variant):
    critic = AttentionCritic(1, OBS, ACT, [16, 16], 2) if variant == "attention" else BaselineCritic(1, OBS, ACT, [16])
    q, _ = critic(torch.randn(B, 1, OBS), torch.rand(B, 1, ACT))
    assert q.shape == (2, B, 1) and torch.isfinite(q).all()


def test_tanh_log_prob_matches_the_naive_formula():
    actor = Actor(OBS, ACT, [16])
    obs = torch.randn(1000, OBS) * 0.1
    torch.manual_seed(1)
    action, log_prob = actor.sample(obs)
    torch.manual_seed(1)
    mean, log_std = actor._distribution(obs)
    u = mean + log_std.exp() * torch.randn_like(mean)
    naive = torch.distributions.Normal(mean, log_std.exp()).log_prob(u).sum(-1)
    naive = naive - torch.log(1 - torch.tanh(u) ** 2).sum(-1)
    torch.testing.assert_close(action, torch.tanh(u))
    torch.testing.assert_close(log_prob, naive, rtol=1e-4, atol=1e-4)
    assert action.abs().max() < 1


@pytest.mark.parametrize("variant", ["attention", "baseline"])
def test_td_target_bootstraps_truncation_but_not_termination(variant):
    agent = SAC(variant, N, OBS, ACT, SMALL)
    reward, next_obs = torch.randn(B), torch.randn(B, N, OBS)
    terminal = agent.td_target(reward, next_obs, torch.ones(B))
    torch.testing.assert_close(terminal, (SMALL.reward_scale * reward)[:, None].expand(B, N))

    torch.manual_seed(7)
    y = agent.td_target(reward, next_obs, torch.zeros(B))
    torch.manual_seed(7)
    next_action, log_prob = agent.actor.sample(next_obs)
    target_q, _ = agent.target_critic(next_obs, next_action)
    soft = torch.minimum(target_q[0], target_q[1]) - SMALL.alpha * log_prob
    torch.testing.assert_close(y, SMALL.reward_scale * reward[:, None] + SMALL.gamma * soft.detach())


def test_polyak_update_and_frozen_critic_in_actor_step():
    agent = SAC("attention", N, OBS, ACT, SMALL)
    batch = (torch.randn(B, N, OBS), torch.rand(B, N, ACT), torch.randn(B), torch.randn(B, N, OBS), torch.zeros(B))
    before_target = [p.clone() for p in agent.target_critic.parameters()]
    agent.update_critic(*batch)
    online = [p.clone() for p in agent.critic.parameters()]
    agent.update_actor(batch[0])
    # The actor step leaves the critic's weights and gradients alone.
    for p, q in zip(agent.critic.parameters(), online, strict=True):
        assert torch.equal(p, q)
    assert all(p.requires_grad for p in agent.critic.parameters())
    agent.update_target()
    for new, old, on in zip(agent.target_critic.parameters(), before_target, online, strict=True):
        torch.testing.assert_close(new, (1 - SMALL.tau) * old + SMALL.tau * on)


@pytest.mark.slow
def test_learns_pendulum_with_a_single_agent_reshape_wrapper():
    cfg = config.load(["config.yaml"])
    cfg = config.deep_merge(
        cfg,
        {
            "sac": {
                "episodes": 20,
                "batch_size": 64,
                "hidden_sizes": [64, 64],
                "buffer_size": 20000,
                "warmup_steps": 400,
                "reward_scale": 1.0,
                "gamma": 0.99,
                "actor_lr": 1e-3,
                "critic_lr": 1e-3,
            },
            "exploration": {"pulse_prob": 0.0, "noise_std": 0.0, "action_bias": [0.0]},
            "train": {"eval_every": 5, "eval_episodes": 3, "checkpoint_every": 100},
        },
    )
    trainer = train.Trainer(cfg, "baseline", 0, env_factory=lambda: AgentAxis(gym.make("Pendulum-v1")))
    trainer.train(progress=False)
    returns = [row["return"] for row in trainer.eval_rows]
    assert returns[0] < -1000, returns  # an untrained policy swings nowhere
    assert returns[-1] > -700, returns  # the learned one swings up and holds
