"""Reference controllers and the held-out evaluation: they act on observation rows only, and scripted flies."""

import numpy as np
import pandas as pd
import pytest

from replication import cli, config
from replication.contracts import REFERENCE_COLUMNS
from replication.episodes import evaluation
from replication.world import controllers
from replication.world.env import MultiUAVEnv


@pytest.fixture(scope="module")
def cfg():
    return config.load(["config.yaml"])


def test_controllers_are_functions_of_the_observation_alone():
    env = MultiUAVEnv()
    for make in (controllers.straight, controllers.scripted):
        policy = make(env.params)
        obs, _ = env.reset(seed=3)
        first = policy(obs.copy())
        now = obs
        for _ in range(5):  # the world moves on; the same observation rows still give the same actions
            now = env.step(policy(now))[0]
        assert np.array_equal(policy(obs.copy()), first)
        assert first.shape == env.action_space.shape and first.dtype == np.float32
        assert (np.abs(first) <= 1).all()


def test_observation_view_reads_back_the_env_state():
    env = MultiUAVEnv()
    obs, info = env.reset(seed=7)
    view = controllers.ObservationView(env.params)
    state = info["uav_state"]
    assert np.allclose(view.position(obs), state[:, :2], atol=0.05)
    assert np.allclose(view.speed(obs), state[:, 2], atol=1e-4)
    assert np.allclose(view.heading(obs), state[:, 3], atol=1e-5)
    assert np.allclose(view.to_target(obs), info["target"][:2] - state[:, :2], atol=0.05)
    to_first = info["obstacles"][0, :2] - state[:, :2]
    assert np.allclose(view.to_obstacles(obs)[:, 0], to_first, atol=0.05)


def test_scripted_succeeds_on_at_least_90_percent_of_50_held_out_seeds():
    env = MultiUAVEnv()
    rows = evaluation.evaluate(controllers.scripted(env.params), env, evaluation.reference_env_seeds(50))
    assert (rows["outcome"] == "success").mean() >= 0.9


def test_reference_seeds_are_their_own_and_held_out(cfg):
    seeds = evaluation.held_out_seeds(cfg["train"]["eval_episodes"])
    assert len(seeds) == cfg["train"]["eval_episodes"] + 200 == len(set(seeds))
    assert evaluation.reference_env_seeds(3) == evaluation.reference_env_seeds(200)[:3]


@pytest.mark.slow
def test_reference_command_writes_the_contracted_table(tmp_path):
    out = tmp_path / "reference.csv"
    assert cli.main(["reference", "--config", "config.yaml", "--out", str(out)]) == 0
    table = pd.read_csv(out)
    assert list(table.columns) == REFERENCE_COLUMNS and list(table["policy"]) == ["random", "straight", "scripted"]
    assert (table["episodes"] >= 200).all()
    rates = table[["success_rate", "collision_rate", "timeout_rate"]].sum(axis=1)
    assert np.allclose(rates, 1.0)
    by = table.set_index("policy")["success_rate"]
    assert by["scripted"] > by["straight"] > by["random"]
    again = tmp_path / "again.csv"
    cli.main(["reference", "--config", "config.yaml", "--out", str(again)])
    assert again.read_bytes() == out.read_bytes(), "the random controller draws from its own seeded stream"
