"""The soft-return measurement: SAC's objective split into its reward and entropy parts, and the critic's Q set
against the realised target, on the real env with a real (untrained) agent."""

import numpy as np
import pytest

from replication import config
from replication.episodes import soft_return
from replication.learn.sac import SAC, SACParams
from replication.world.env import MultiUAVEnv


def _smoke(overlay=None):
    return config.validate(config.deep_merge(config.load(["config.yaml", "tests/smoke.yaml"]), overlay or {}))


def test_the_discounted_tail_sums_what_follows_each_step():
    tail = soft_return._discounted_tail(np.array([[1.0], [2.0], [4.0]]), 0.5)
    np.testing.assert_allclose(tail[:, 0], [1 + 0.5 * 2 + 0.25 * 4, 2 + 0.5 * 4, 4.0])


def test_a_policy_s_soft_return_is_its_reward_and_entropy_parts_and_the_table_has_every_outcome():
    cfg = _smoke()
    env = MultiUAVEnv(config=cfg["env"])
    n, obs_dim = env.observation_space.shape
    agent = SAC("baseline", n, obs_dim, env.action_space.shape[1], SACParams(hidden_sizes=(16, 16)))
    table = soft_return.measure({"untrained": (agent, cfg)}, [1, 2, 3], demonstrated=cfg)
    rows = table.set_index(["policy", "outcome"])
    whole = rows.loc[("untrained", "all")]
    assert whole["episodes"] == 3
    assert whole["soft_return"] == pytest.approx(whole["reward_part"] + whole["entropy_part"])
    assert whole["q_bias"] == pytest.approx(whole["q_predicted"] - whole["q_realised"])
    assert np.isfinite(whole[["q_predicted", "q_realised"]].astype(float)).all() and -1 <= whole["q_corr"] <= 1
    assert -1 <= whole["grad_to_scripted"] <= 1
    demonstrated = table[table["policy"].str.startswith("demonstrated")]
    assert demonstrated["entropy_part"].isna().all() and demonstrated["reward_part"].notna().all()
    again = soft_return.measure({"untrained": (agent, cfg)}, [1, 2, 3], demonstrated=cfg)
    assert again.equals(table), "its own seeded draws: the same table twice"


def test_a_learned_alpha_is_refused_naming_the_key():
    with pytest.raises(config.ConfigError, match="sac.alpha: got 'auto'"):
        soft_return._objective({"sac": {"alpha": "auto", "gamma": 0.98, "reward_scale": 0.25}})


def test_the_critic_s_pull_is_the_cosine_of_its_action_gradient_with_the_step_to_the_scripted_action():
    import torch

    cfg = _smoke({"sac": {"actor_gradient": "own"}})
    env = MultiUAVEnv(config=cfg["env"])
    n, obs_dim = env.observation_space.shape
    params = SACParams(hidden_sizes=(16, 16), actor_gradient="own")
    agent = SAC("attention", n, obs_dim, env.action_space.shape[1], params)
    obs, _ = env.reset(seed=4)
    observed, action = torch.from_numpy(obs)[None], torch.zeros(1, n, env.action_space.shape[1])
    drawn = action.clone().requires_grad_(True)
    (gradient,) = torch.autograd.grad(agent.policy_q(observed, drawn).min(dim=0).values.sum(), drawn)
    along = soft_return._pull_to_scripted(agent, observed, action, gradient[0].numpy())  # scripted = a + gradient
    np.testing.assert_allclose(along, np.ones(n), rtol=1e-5)
    against = soft_return._pull_to_scripted(agent, observed, action, -gradient[0].numpy())
    np.testing.assert_allclose(against, -np.ones(n), rtol=1e-5)
