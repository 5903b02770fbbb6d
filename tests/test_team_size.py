"""Teams of 5 and 8 UAVs: the env, its PettingZoo view, both critics, the reference controllers, a recording and
the episode and attention figures all follow N (the team-size study, paper/scaling.yaml)."""

import numpy as np
import pytest
import torch
from gymnasium.utils.env_checker import check_env
from test_record import read_rrd

from replication import config
from replication.episodes import figures, recording
from replication.episodes.evaluation import reference_controllers
from replication.learn import train
from replication.learn.sac import SAC, SACParams
from replication.world.env import UAV_COLORS, EnvParams, MultiUAVEnv
from replication.world.parallel_env import parallel_env

TEAMS = (5, 8)


def team_cfg(n: int) -> dict:
    """The smoke config with n UAVs (a departure, so listed), one seed, tiny budget."""
    overlay = {"env": {"n_uavs": n}, "departures": {"env.n_uavs": "team size"}, "sac": {"episodes": 3}}
    return config.validate(config.deep_merge(config.load(["config.yaml", "tests/smoke.yaml"]), overlay))


@pytest.mark.parametrize("n", TEAMS)
def test_env_and_parallel_view_follow_the_team_size(n):
    env = MultiUAVEnv(params=EnvParams(n_uavs=n))
    check_env(env, skip_render_check=True)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (n, 5 + 3 + 3 * 5 + 4 * (n - 1)) and env.action_space.shape == (n, 2)
    _, _, _, _, info = env.step(np.zeros((n, 2), np.float32))
    assert all(v.shape == (n,) for v in info["reward_terms"].values())
    assert len(set(UAV_COLORS[:n])) == n, "a distinct colour per UAV"
    view = parallel_env(params=EnvParams(n_uavs=n))
    observations, _ = view.reset(seed=0)
    assert sorted(observations) == sorted(f"uav_{i}" for i in range(n))


@pytest.mark.parametrize("n", TEAMS)
@pytest.mark.parametrize("variant", ["attention", "baseline"])
def test_both_critics_update_at_the_team_size(n, variant):
    obs_dim = MultiUAVEnv(params=EnvParams(n_uavs=n)).params.obs_dim
    agent = SAC(variant, n, obs_dim, 2, SACParams(hidden_sizes=(16, 16)))
    batch = (torch.rand(8, n, obs_dim), torch.rand(8, n, 2), torch.rand(8, n), torch.rand(8, n, obs_dim), torch.zeros(8))
    loss, entropy, _ = agent.update_critic(*batch)
    assert np.isfinite(loss) and (entropy is None) == (variant == "baseline")
    q, weights = agent.critic(batch[0], batch[1], need_weights=True)
    assert q.shape == (2, 8, n)
    if variant == "attention":
        assert weights.shape == (2, 8, 2, n, n)
        torch.testing.assert_close(weights.sum(-1), torch.ones(2, 8, 2, n))


@pytest.mark.parametrize("n", TEAMS)
def test_reference_controllers_fly_the_whole_team(n):
    cfg = team_cfg(n)
    env = MultiUAVEnv(config=cfg["env"])
    for name, policy in reference_controllers(cfg).items():
        obs, _ = env.reset(seed=1)
        action = policy(obs)
        assert action.shape == (n, 2) and np.all(np.abs(action) <= 1), name


@pytest.mark.parametrize("n", TEAMS)
def test_a_trained_team_records_and_draws_every_uav(n, tmp_path):
    cfg = team_cfg(n)
    run_dir = tmp_path / "run"
    train.run(cfg, "attention", 0, run_dir, progress=False)
    summary = recording.record(cfg, run_dir, tmp_path / "team.rrd", episodes=1)
    assert summary["variant"] == "attention"
    _, static, rows = read_rrd(tmp_path / "team.rrd")
    for i in range(1, n + 1):  # entities number the UAVs from 1, as the figures do
        for part in ("position", "trail", "heading"):
            assert f"/episode_0/world/uav_{i}/{part}" in rows
    assert f"/episode_0/world/uav_{n + 1}/position" not in rows
    out = figures.attention_figure(cfg, run_dir, tmp_path / "att.png", None)
    assert out["heads"] == 2 and (tmp_path / "att.png").stat().st_size > 0
    figures.episode_figure(cfg, run_dir, tmp_path / "ep.png", None)
    assert (tmp_path / "ep.png").stat().st_size > 0
