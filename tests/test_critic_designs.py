"""The critic designs the critic bench screens (issue 44), each a departure knob off by default: what each changes,
at smoke size, on the real env and real SAC steps."""

import numpy as np
import pandas as pd
import pytest
import torch

from replication import config
from replication.errors import ConfigError
from replication.learn import train
from replication.learn.critics import BaselineCritic, OwnRowCritic, make_critic
from replication.learn.replay import ReplayBuffer
from replication.learn.sac import SAC, SACParams
from replication.world import controllers
from replication.world.env import MultiUAVEnv
from replication.world.symmetry import mirrors, reflect_layout

N, OBS, ACT = 3, 31, 2


def _smoke(overlay: dict) -> dict:
    return config.validate(config.deep_merge(config.load(["config.yaml", "tests/smoke.yaml"]), overlay))


def _batch(batch: int = 16, seed: int = 0):
    g = torch.Generator().manual_seed(seed)
    obs, act = torch.rand(batch, N, OBS, generator=g), torch.rand(batch, N, ACT, generator=g) * 2 - 1
    return obs, act, torch.rand(batch, N, generator=g), torch.rand(batch, N, OBS, generator=g), torch.zeros(batch)


def test_the_factored_baseline_keeps_its_own_row_apart_and_the_attention_critic_is_built_as_it_is():
    joint = BaselineCritic(N, OBS, ACT, [32, 32])
    factored = BaselineCritic(N, OBS, ACT, [32, 32], factored=True)
    obs, act, *_ = _batch()
    assert factored(obs, act)[0].shape == joint(obs, act)[0].shape == (2, 16, N)
    # The first layer is a local part on (o_i, a_i) and an interaction part on the others' rows.
    assert factored.local.weight.shape == (2, OBS + ACT, 32)
    assert factored.interaction.weight.shape == (2, (N - 1) * (OBS + ACT), 32)
    # Agent i's own row moves only Q_i's local input: zeroing the interaction part leaves Q_i a function of row i.
    with torch.no_grad():
        factored.interaction.weight.zero_()
        factored.interaction.bias.zero_()
        moved = obs.clone()
        moved[:, 1] += 0.5
        q, q_moved = factored(obs, act)[0], factored(moved, act)[0]
    assert torch.equal(q[:, :, 0], q_moved[:, :, 0]) and not torch.equal(q[:, :, 1], q_moved[:, :, 1])
    attention = make_critic("attention", N, OBS, ACT, [32, 32], 2, factored=True)
    assert sum(p.numel() for p in attention.parameters()) == sum(
        p.numel() for p in make_critic("attention", N, OBS, ACT, [32, 32], 2).parameters()
    )
    assert SACParams().critic_input == "joint"


def test_a_terminal_share_draws_that_share_from_terminal_rows_and_zero_draws_as_before():
    buffer = ReplayBuffer(200, N, OBS, ACT)
    for t in range(200):
        buffer.add(np.full((N, OBS), t), np.zeros((N, ACT)), 0.0, np.zeros((N, OBS)), terminated=t % 50 == 49)
    obs = buffer.sample(np.random.default_rng(0), 128, terminal_share=0.25)[0]
    drawn = obs[:, 0, 0].numpy()
    assert np.count_nonzero(drawn % 50 == 49) >= 32
    uniform = buffer.sample(np.random.default_rng(1), 128)[0][:, 0, 0].numpy()
    assert np.array_equal(uniform, np.random.default_rng(1).integers(0, 200, size=128).astype(np.float32))
    assert SACParams().critic_terminal_share == 0.0


REWARDS = {"collision": -10.0, "completion": 200 / 15}


@pytest.mark.parametrize("kind", ["critic", "own"])
def test_the_event_critics_split_off_their_terms_and_q_is_the_weighted_sum(kind):
    torch.manual_seed(0)
    params = SACParams(hidden_sizes=(16, 16), collision_critic=kind, completion_critic=kind)
    agent = SAC("attention", N, OBS, ACT, params, event_rewards=REWARDS)
    collision, completion = agent.events
    assert (type(collision.critic) is OwnRowCritic) == (kind == "own")
    obs, act, reward, next_obs, terminated = _batch()
    collided, reached = torch.zeros(16, N), torch.zeros(16, N)
    collided[:4, 0], reached[4:6, 2], terminated[:6] = 1.0, 1.0, 1.0
    with torch.no_grad():
        task = agent.critic(obs, act)[0]
        crash, reach = (torch.sigmoid(e.critic(obs, act)[0]) for e in agent.events)
        assert torch.allclose(agent.q(obs, act), task + 0.25 * -10.0 * crash + 0.25 * 200 / 15 * reach)
        bootstrap = 0.98 * (1.0 - terminated)[:, None]
        z = collision.td_target(collided, next_obs, act, bootstrap)
    assert torch.equal(z[:4, 0], torch.ones(4)) and torch.equal(z[:6, 1:], torch.zeros(6, N - 1))
    assert (z[6:] > 0).all() and (z[6:] < 0.98).all()  # discounted: the next step's risk, times gamma
    # The task critic's target is r_i without the events' terms: the same update with the terms added back to a
    # one-event-free reward gives the same task loss.
    before = [p.clone() for e in agent.events for p in e.critic.parameters()]
    agent.update_critic(obs, act, reward, next_obs, terminated, collided=collided, reached=reached)
    after = [p for e in agent.events for p in e.critic.parameters()]
    assert all(not torch.equal(b, p) for b, p in zip(before, after, strict=True) if b.dim() == 3)
    with pytest.raises(ConfigError, match="sac.collision_critic"):
        SAC("baseline", N, OBS, ACT, params)
    assert SACParams().collision_critic == SACParams().completion_critic == "none"


def test_the_task_critic_of_an_event_split_is_fitted_to_the_reward_without_the_event_s_term():
    torch.manual_seed(0)
    split = SAC("baseline", N, OBS, ACT, SACParams(hidden_sizes=(16,), collision_critic="own"), event_rewards=REWARDS)
    obs, act, reward, next_obs, terminated = _batch()
    collided = torch.zeros(16, N)
    collided[:3, 1], terminated[:3] = 1.0, 1.0
    torch.manual_seed(1)
    with torch.no_grad():
        next_action, next_log_prob = split.actor.sample(next_obs)
        y = split.td_target(reward + 10.0 * collided, next_obs, terminated, None, next_action, next_log_prob)
        q = split.critic(obs, act)[0]
        task_loss = 0.5 * sum(torch.nn.functional.mse_loss(q[k], y).item() for k in range(2))
        bootstrap = 0.98 * (1.0 - terminated)[:, None]
        z = split.events[0].td_target(collided, next_obs, next_action, bootstrap)
        logits = split.events[0].critic(obs, act)[0]
        event_loss = torch.nn.functional.binary_cross_entropy_with_logits(logits, z.expand_as(logits)).item()
    torch.manual_seed(1)
    loss, _, _ = split.update_critic(obs, act, reward, next_obs, terminated, collided=collided)
    assert loss == pytest.approx(task_loss + event_loss, rel=1e-5)


def test_the_collision_critic_needs_per_agent_one_step_targets_in_episodes_a_collision_ends():
    with pytest.raises(ConfigError, match=r"sac.reward_assignment: got 'team', expected 'per_agent'"):
        _smoke({"sac": {"collision_critic": "own"}})
    with pytest.raises(ConfigError, match=r"sac.n_step: got 2, expected 1"):
        _smoke({"sac": {"completion_critic": "critic", "reward_assignment": "per_agent", "n_step": 2}})
    with pytest.raises(ConfigError, match=r"sac.collision_critic: got 'yes'"):
        _smoke({"sac": {"collision_critic": "yes", "reward_assignment": "per_agent"}})
    _smoke({"sac": {"collision_critic": "own", "reward_assignment": "per_agent"}})


@pytest.mark.parametrize("frame", ["heading", "world"])
def test_each_mirror_maps_a_trajectory_of_the_world_to_the_reflected_world_s(frame):
    cfg = _smoke({"env": {"observation_frame": frame, "obstacle_order": "nearest"}})["env"]
    env, reflected = MultiUAVEnv(config=cfg), MultiUAVEnv(config=cfg)
    across = mirrors(env.params)
    for seed in range(3):
        obs, _ = env.reset(seed=seed)
        layout = env.layout
        for k, horizontal in enumerate((True, False)):
            m = across[k]
            env.reset(options={"layout": layout})
            mirrored, _ = reflected.reset(options={"layout": reflect_layout(layout, env.params, horizontal)})
            o, expert = obs, controllers.scripted(env.params)
            for _ in range(25):
                np.testing.assert_allclose(m.obs_offset + m.obs_sign * o, mirrored, atol=1e-6)
                action = expert(o)
                o, reward, terminated, truncated, info = env.step(action)
                mirrored, reward_m, terminated_m, _, info_m = reflected.step(m.act_sign * action)
                assert reward == pytest.approx(reward_m, abs=1e-9) and terminated == terminated_m
                if terminated or truncated:
                    break


def test_the_mirror_augmentation_reflects_whole_rows_and_is_off_by_default():
    env = MultiUAVEnv()
    agent = SAC("baseline", N, OBS, ACT, SACParams(hidden_sizes=(16,), critic_mirror=True), mirrors=mirrors(env.params))
    obs, act, _, next_obs, _ = _batch(64)
    torch.manual_seed(0)
    o, a, o2, a2 = agent._mirrored(obs, act, next_obs, act)
    offsets, signs, turns = agent.mirror_maps
    for row in range(64):  # one map per row, the same for its observation, action and next observation
        k = next(k for k in range(len(signs)) if torch.allclose(o[row], offsets[k] + signs[k] * obs[row]))
        assert torch.allclose(o2[row], offsets[k] + signs[k] * next_obs[row])
        assert torch.equal(a[row], turns[k] * act[row]) and torch.equal(a2[row], turns[k] * act[row])
    assert not torch.equal(o, obs)
    assert SAC("baseline", N, OBS, ACT, SACParams(hidden_sizes=(16,))).mirror_maps is None
    with pytest.raises(ConfigError, match="sac.critic_mirror"):
        SAC("baseline", N, OBS, ACT, SACParams(hidden_sizes=(16,), critic_mirror=True))


def test_weight_decay_makes_the_critic_s_optimiser_adamw_and_leaves_the_actor_s_adam():
    agent = SAC("baseline", N, OBS, ACT, SACParams(hidden_sizes=(16,), critic_weight_decay=0.1))
    assert isinstance(agent.critic_optimizer, torch.optim.AdamW)
    assert agent.critic_optimizer.param_groups[0]["weight_decay"] == 0.1
    assert type(agent.actor_optimizer) is torch.optim.Adam
    assert type(SAC("baseline", N, OBS, ACT, SACParams(hidden_sizes=(16,))).critic_optimizer) is torch.optim.Adam


@pytest.mark.parametrize("variant", ["attention", "baseline"])
def test_a_histogram_critic_reads_q_as_its_mean_fits_a_target_by_hl_gauss_and_saves_its_support(tmp_path, variant):
    from replication.learn.model import load_model, save_model

    params = SACParams(
        hidden_sizes=(16, 16), critic_value_bins=41, critic_value_min=-5.0, critic_value_max=15.0, critic_lr=3e-3
    )
    torch.manual_seed(0)
    agent = SAC(variant, N, OBS, ACT, params)
    obs, act, reward, next_obs, terminated = _batch()
    logits = agent.critic(obs, act)[0]
    assert logits.shape == (2, 16, N, 41)
    histogram = agent.value_histogram
    assert torch.allclose(agent.q(obs, act), torch.softmax(logits, -1) @ histogram.centres)
    # A target spread over the bins: its own histogram's mean is the target, inside the range and clipped outside.
    y = torch.tensor([[-7.0, 0.3, 9.9]])
    probs = torch.special.ndtr((histogram.edges - y.clamp(-5, 15)[..., None]) / histogram.sigma).diff(dim=-1)
    mean = (probs / probs.sum(-1, keepdim=True)) @ histogram.centres
    assert mean[0, 1:].tolist() == pytest.approx([0.3, 9.9], abs=1e-3) and mean[0, 0] < -4.4
    terminal = torch.ones(16)  # a terminal batch: the target is the scaled reward itself, 0 or 4 here
    reward = torch.where(torch.arange(16)[:, None] < 8, 0.0, 16.0).expand(16, N)
    for _ in range(400):
        agent.update_critic(obs, act, reward, next_obs, terminal)
    assert torch.allclose(agent.q(obs, act), params.reward_scale * reward, atol=0.1)
    save_model(tmp_path / "model.pt", agent, "0" * 16)
    loaded = load_model(tmp_path / "model.pt")
    assert (loaded.params.critic_value_min, loaded.params.critic_value_max) == (-5.0, 15.0) and torch.equal(
        loaded.q(obs, act), agent.q(obs, act)
    )
    with pytest.raises(ConfigError, match="sac.critic_value_bins"):
        SAC(variant, N, OBS, ACT, SACParams(hidden_sizes=(16, 16), critic_value_bins=1))


@pytest.mark.parametrize("variant", ["attention", "baseline"])
def test_an_ensemble_fits_k_critics_to_one_target_the_min_of_a_random_pair_and_is_read_as_their_mean(tmp_path, variant):
    from replication.learn.model import load_model, save_model

    torch.manual_seed(0)
    agent = SAC(variant, N, OBS, ACT, SACParams(hidden_sizes=(16, 16), critic_ensemble=5, critic_lr=3e-3))
    obs, act, reward, next_obs, terminated = _batch()
    q = agent.q(obs, act)
    assert q.shape == (5, 16, N) and torch.equal(agent.read(q), q.mean(dim=0))
    # The target's minimum is over two of the five target critics, drawn by torch's stream for each update.
    next_action = act.flip(0)
    state = torch.random.get_rng_state()
    pair = torch.randperm(5)[:2]
    torch.random.set_rng_state(state)
    y = agent.td_target(reward, next_obs, terminated, next_action=next_action)
    target_q = agent.target_critic(next_obs, next_action)[0]
    assert torch.allclose(y, agent.params.reward_scale * reward + agent.params.gamma * target_q[pair].min(0).values)
    if variant == "baseline":  # the loss is SAC's, whichever critic: every member fitted to the terminal target
        for _ in range(600):
            agent.update_critic(obs, act, reward, next_obs, torch.ones(16))
        assert torch.allclose(agent.q(obs, act), agent.params.reward_scale * reward, atol=0.05)
    save_model(tmp_path / "model.pt", agent, "0" * 16)
    assert torch.equal(load_model(tmp_path / "model.pt").q(obs, act), agent.q(obs, act))
    twin = SAC(variant, N, OBS, ACT, SACParams(hidden_sizes=(16, 16)))
    twin_q = twin.q(obs, act)
    assert twin_q.shape == (2, 16, N) and torch.equal(twin.read(twin_q), twin_q.min(0).values)
    with pytest.raises(ConfigError, match="sac.critic_ensemble: got 2"):
        SAC(variant, N, OBS, ACT, SACParams(hidden_sizes=(16, 16), critic_ensemble=2))


@pytest.mark.parametrize("variant", ["attention", "baseline"])
def test_dropout_perturbs_the_critic_in_training_only_and_q_is_read_without_it(tmp_path, variant):
    from replication.learn.model import load_model, save_model

    torch.manual_seed(0)
    params = SACParams(hidden_sizes=(16, 16), critic_dropout=0.5, critic_layer_norm=True)
    agent = SAC(variant, N, OBS, ACT, params)
    obs, act, *_ = _batch()
    assert not torch.equal(agent.q(obs, act), agent.q(obs, act))  # training: each pass drops other units
    with agent.evaluating():
        read = agent.q(obs, act)
        assert torch.equal(read, agent.q(obs, act))
    assert agent.critic.training and agent.target_critic.training  # the target is dropped as in DroQ
    save_model(tmp_path / "model.pt", agent, "0" * 16)
    loaded = load_model(tmp_path / "model.pt")
    assert loaded.params.critic_dropout == 0.5 and torch.equal(loaded.q(obs, act), read)
    plain = SAC(variant, N, OBS, ACT, SACParams(hidden_sizes=(16, 16)))
    assert torch.equal(plain.q(obs, act), plain.q(obs, act))
    with pytest.raises(ConfigError, match="sac.critic_dropout: got 1.0"):
        SAC(variant, N, OBS, ACT, SACParams(hidden_sizes=(16, 16), critic_dropout=1.0))


def test_an_ensemble_or_dropout_beside_an_event_critic_or_a_twin_sized_ensemble_is_refused_before_any_work():
    params = SACParams(hidden_sizes=(16, 16), critic_ensemble=3, collision_critic="own")
    with pytest.raises(ConfigError, match="sac.critic_ensemble, sac.critic_dropout: got 3, 0.0 beside an event"):
        SAC("baseline", N, OBS, ACT, params, event_rewards={"collision": -150.0})
    events = {"collision_critic": "own", "reward_assignment": "per_agent"}
    with pytest.raises(ConfigError, match=r"sac.critic_dropout: got 0.01, expected 0 wherever sac.collision_critic"):
        _smoke({"sac": {**events, "critic_dropout": 0.01}})
    with pytest.raises(ConfigError, match=r"sac.critic_ensemble: got 2, expected 0 \(the paper's twin\) or at least 3"):
        _smoke({"sac": {"critic_ensemble": 2}})
    with pytest.raises(ConfigError, match=r"sac.critic_dropout: got 1"):
        _smoke({"sac": {"critic_dropout": 1}})
    _smoke({"sac": {"critic_ensemble": 10, "critic_dropout": 0.01, "critic_layer_norm": True}})


@pytest.mark.parametrize("variant", ["attention", "baseline"])
def test_the_critic_s_own_widths_size_the_critics_and_leave_the_actor_at_hidden_sizes(tmp_path, variant):
    from replication.learn.model import load_model, save_model

    agent = SAC(variant, N, OBS, ACT, SACParams(hidden_sizes=(32, 32), critic_hidden_sizes=(8, 8)))
    assert {p.shape[-1] for p in agent.critic.parameters() if p.dim() == 3} <= {8, 1}
    assert [m.out_features for m in agent.actor.modules() if isinstance(m, torch.nn.Linear)][0] == 32
    save_model(tmp_path / "model.pt", agent, "0" * 16)
    loaded = load_model(tmp_path / "model.pt")
    obs, act, *_ = _batch()
    assert loaded.params.critic_hidden_sizes == (8, 8) and torch.equal(loaded.q(obs, act), agent.q(obs, act))
    assert SACParams.from_config({"critic_hidden_sizes": [8, 8]}).critic_hidden_sizes == (8, 8)
    with pytest.raises(ConfigError, match=r"sac.critic_hidden_sizes: got \[63, 64\], expected a first width"):
        _smoke({"sac": {"critic_hidden_sizes": [63, 64]}})
    with pytest.raises(ConfigError, match=r"sac.critic_hidden_sizes"):
        _smoke({"sac": {"critic_hidden_sizes": [64]}})


@pytest.mark.slow
@pytest.mark.parametrize("variant", ["attention", "baseline"])
def test_an_ensemble_with_dropout_and_its_own_widths_trains_at_smoke_size_and_resumes_byte_for_byte(tmp_path, variant):
    designs = {"critic_ensemble": 3, "critic_dropout": 0.01, "critic_layer_norm": True, "critic_hidden_sizes": [8, 8]}
    designs["episodes"] = 6
    cfg = _smoke({"sac": designs})
    whole = train.Trainer(cfg, variant, 0)
    whole.train(checkpoint=tmp_path / "ckpt.pt", progress=False)
    assert whole.agent.critic.members == 3
    resumed = train.Trainer(cfg, variant, 0)
    resumed.load_checkpoint(tmp_path / "ckpt.pt")
    resumed.train(progress=False)
    pd.testing.assert_frame_equal(pd.DataFrame(resumed.episode_rows), pd.DataFrame(whole.episode_rows))


@pytest.mark.slow
@pytest.mark.parametrize("variant", ["attention", "baseline"])
def test_every_critic_design_at_once_trains_at_smoke_size_and_resumes_byte_for_byte(tmp_path, variant):
    designs = {
        "critic_input": "factored",
        "critic_terminal_share": 0.25,
        "collision_critic": "own",
        "completion_critic": "critic",
        "critic_mirror": True,
        "critic_weight_decay": 0.1,
        "critic_value_bins": 21,
        "reward_assignment": "per_agent",
        "episodes": 6,
    }
    cfg = _smoke({"sac": designs})
    whole = train.Trainer(cfg, variant, 0)
    whole.train(checkpoint=tmp_path / "ckpt.pt", progress=False)
    assert whole.buffer.collided[: whole.buffer.size].any() or whole.buffer.reached[: whole.buffer.size].any()
    resumed = train.Trainer(cfg, variant, 0)
    resumed.load_checkpoint(tmp_path / "ckpt.pt")
    resumed.train(progress=False)
    pd.testing.assert_frame_equal(pd.DataFrame(resumed.episode_rows), pd.DataFrame(whole.episode_rows))


def test_the_compute_claim_counts_the_update_of_a_critic_that_reads_the_world():
    """train_gflop builds the update with the world's design inputs, so a mirrored critic's update is counted (it
    was refused: no mirrors), at the plain update's FLOPs (each batch row reflected once, no extra products)."""
    from replication.checks import compute
    from replication.learn import flops
    from replication.learn.train import critic_design_inputs
    from replication.world.env import MultiUAVEnv

    cfg = config.load(["config.yaml"])
    mirrored = {**cfg, "sac": {**cfg["sac"], "critic_mirror": True}}
    runs = pd.DataFrame({"variant": ["baseline"], "update_rounds": [10]})
    plain, reflected = (compute.with_train_gflop(runs, c)["train_gflop"].iloc[0] for c in (cfg, mirrored))
    assert reflected == plain > 0
    env = MultiUAVEnv(config=cfg["env"])
    shape = (*env.observation_space.shape, env.action_space.shape[1])
    params = SACParams.from_config(cfg["sac"])
    assert flops.update_gflop("baseline", *shape, params, critic_design_inputs(env)) == plain / 10
