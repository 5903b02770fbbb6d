"""Teams of 5 and 8 UAVs: the env, its PettingZoo view, both critics, the reference controllers, a recording and
the episode and attention figures all follow N (the team-size study, paper/scaling.yaml)."""

import numpy as np
import pandas as pd
import pytest
import torch
from gymnasium.utils.env_checker import check_env
from test_record import read_rrd

from replication import cli, config
from replication.episodes import figures, recording
from replication.episodes.evaluation import reference_controllers
from replication.learn import train
from replication.learn.sac import SAC, SACParams
from replication.world.env import MultiUAVEnv
from replication.world.parallel_env import parallel_env
from replication.world.params import EnvParams
from replication.world.rendering import UAV_COLORS

TEAMS = (5, 8)


def team_cfg(n: int) -> dict:
    """The smoke config with n UAVs (a departure, so listed), one seed, tiny budget."""
    overlay = {"env": {"n_uavs": n}, "departures": {"env.n_uavs": "team size"}, "sac": {"episodes": 6}}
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
    batch = (
        torch.rand(8, n, obs_dim),
        torch.rand(8, n, 2),
        torch.rand(8, n),
        torch.rand(8, n, obs_dim),
        torch.zeros(8),
    )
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


@pytest.mark.slow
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


def _team(tmp_path, n: int) -> tuple[str, list[str], str]:
    """Smoke runs (2 critics x 1 seed) of a team of n, with their final_eval.csv and the team's reference.csv."""
    cfg = config.validate(config.deep_merge(team_cfg(n), {"sac": {"warmup_steps": 20}}))  # updates in 6 episodes
    folder = tmp_path / f"n{n}"
    run_config = folder / "config.yaml"
    folder.mkdir()
    run_config.write_text(config.config_slice(cfg, config.RUN_SECTIONS))
    runs = []
    for variant in ("attention", "baseline"):
        for seed in (0,):  # one seed per critic: the summary's arithmetic, not its statistics, is under test
            run_dir = folder / variant / f"seed{seed}"
            train.run(cfg, variant, seed, run_dir, progress=False)
            argv = ["final-eval", "--config", str(run_config), "--run", str(run_dir), "--variant", variant]
            assert cli.main([*argv, "--seed", str(seed), "--out", str(run_dir / "final_eval.csv")]) == 0
            runs.append(str(run_dir))
    reference = folder / "reference.csv"
    assert cli.main(["reference", "--config", str(run_config), "--out", str(reference)]) == 0
    return str(run_config), runs, str(reference)


@pytest.mark.slow
def test_the_team_size_summary_is_recomputed_from_the_run_files(tmp_path, smoke_dag, smoke_cfg, smoke_runs):
    three = tmp_path / "three.yaml"  # N = 3: the smoke DAG's runs, final evaluations and references
    three.write_text(config.config_slice(smoke_cfg, config.RUN_SECTIONS))
    reference = smoke_dag / smoke_cfg["figures"] / "reference.csv"
    teams = {3: (str(three), [str(d) for d in smoke_runs.values()], str(reference)), 5: _team(tmp_path, 5)}
    stats_cfg = tmp_path / "stats.yaml"
    stats_cfg.write_text(config.config_slice(config.load(["config.yaml", "tests/smoke.yaml"]), ["stats"]))
    outs = {k: tmp_path / f"out.{k}" for k in ("csv", "md", "effects", "png", "svg")}
    argv = ["team-size", "--config", str(stats_cfg), "--team", *[f"{n}:{c}:{r}" for n, (c, _, r) in teams.items()]]
    argv += ["--run", *[f"{n}:{d}" for n, (_, runs, _) in teams.items() for d in runs]]
    argv += [x for k, path in outs.items() for x in (f"--out-{k}", str(path))]
    assert cli.main(argv) == 0
    summary = pd.read_csv(outs["csv"])
    assert list(summary[["n_uavs", "variant"]].itertuples(index=False, name=None)) == [
        (3, "attention"),
        (3, "baseline"),
        (5, "attention"),
        (5, "baseline"),
    ]
    for row in summary.itertuples():
        finals = pd.concat(pd.read_csv(f"{d}/final_eval.csv") for d in teams[row.n_uavs][1] if f"/{row.variant}/" in d)
        per_seed = finals.groupby("seed")["outcome"]
        assert row.n_seeds == (2 if row.n_uavs == 3 else 1)
        assert row.heldout_success == pytest.approx(per_seed.apply(lambda o: (o == "success").mean()).mean(), abs=1e-6)
        assert row.uav_collision_rate == pytest.approx((finals["outcome"] == "collision_uav").mean(), abs=1e-6)
        assert row.obstacle_collision_rate == pytest.approx(
            (finals["outcome"] == "collision_obstacle").mean(), abs=1e-6
        )
        assert row.steps == pytest.approx(finals["steps"].mean(), abs=1e-4)
        assert row.heldout_success_ci_low <= row.heldout_success <= row.heldout_success_ci_high
        assert row.train_gflop > 0 and row.wall_seconds > 0
    effects = pd.read_csv(outs["effects"])
    for e in effects.itertuples():
        part = summary[summary["n_uavs"] == e.n_uavs].set_index("variant")["heldout_success"]
        assert e.effect == pytest.approx(part["attention"] - part["baseline"], abs=1e-6)
    text = outs["md"].read_text()
    assert "Verdict: " in text and "Teams of 5 UAVs depart from the paper" in text
    assert outs["png"].stat().st_size > 0 and outs["svg"].read_text().startswith("<?xml")
