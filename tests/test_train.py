"""Training runs: output contract, byte-identical reruns, SIGKILL + resume, refused checkpoints, the guard."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import pandas as pd
import pytest

from replication import cli, config
from replication.analysis import aggregate
from replication.checks import compute
from replication.contracts import ROUND_GFLOP_FIELD
from replication.errors import CheckpointError, ConfigError, NonFiniteLoss
from replication.learn import train
from replication.world.env import MultiUAVEnv

ROOT = Path(__file__).resolve().parent.parent
SMOKE = [str(ROOT / "config.yaml"), str(ROOT / "tests" / "smoke.yaml")]


@pytest.fixture(scope="module")
def cfg():
    return config.load(SMOKE)


def train_argv(out: Path, variant="attention", seed=0, checkpoint: Path | None = None, extra=()) -> list[str]:
    """``replication train``'s arguments for a smoke run; cli.main takes them in this process (no interpreter start)."""
    argv = ["train", *sum((["--config", c] for c in [*SMOKE, *extra]), [])]
    argv += ["--variant", variant, "--seed", str(seed), "--out", str(out), "--no-progress"]
    return argv + (["--checkpoint", str(checkpoint)] if checkpoint is not None else [])


def train_cli(*args, **kwargs) -> list[str]:
    """The same as a command of its own process, for a test that kills it."""
    return [sys.executable, "-m", "replication", *train_argv(*args, **kwargs)]


@pytest.mark.parametrize("variant", ["attention", "baseline"])
def test_run_writes_the_contracted_files(tmp_path, cfg, variant):
    provenance = train.run(cfg, variant, 0, tmp_path, progress=False)
    episodes = pd.read_csv(tmp_path / "episodes.csv")
    assert list(episodes.columns) == train.EPISODE_COLUMNS
    assert episodes["episode"].tolist() == list(range(1, cfg["sac"]["episodes"] + 1))
    assert set(episodes["outcome"]) <= {"success", "collision_obstacle", "collision_uav", "timeout"}
    assert (episodes["steps"] <= cfg["env"]["max_steps"]).all()
    assert (episodes["success"] == (episodes["outcome"] == "success")).all()
    assert episodes["env_steps_total"].tolist() == episodes["steps"].cumsum().tolist()
    assert episodes["coverage"].between(0, 1).all()
    trained = episodes.dropna(subset=["critic_loss"])
    assert len(trained) > 0 and np.isfinite(trained["actor_loss"]).all()
    assert trained["attention_entropy"].notna().all() == (variant == "attention")
    evals = pd.read_csv(tmp_path / "eval.csv")
    assert list(evals.columns) == train.EVAL_COLUMNS
    every = cfg["train"]["eval_every"]
    assert evals["episode"].tolist() == list(range(every, cfg["sac"]["episodes"] + 1, every))
    assert evals["success_rate"].between(0, 1).all()
    assert (tmp_path / "model.pt").stat().st_size > 0
    stored = json.loads((tmp_path / "provenance.json").read_text())
    assert stored["torch_threads"] == 1 and stored["env_steps"] == episodes["steps"].sum()
    assert stored["config_hash"] == provenance["config_hash"] == config.config_hash(cfg)
    for key in ("git_commit", "git_dirty", "packages", "cpu", "cpu_capability", "wall_seconds", "update_rounds"):
        assert key in stored
    # The GFLOP of an update round it records is the count the compute claim makes from the config, to the bit.
    recorded = aggregate.read_provenance([tmp_path])
    assert stored[ROUND_GFLOP_FIELD] > 0 and ROUND_GFLOP_FIELD in recorded
    counted = compute.with_train_gflop(recorded.drop(columns=[ROUND_GFLOP_FIELD]), cfg)
    pd.testing.assert_frame_equal(compute.with_train_gflop(recorded, cfg), counted, check_exact=True)


@pytest.mark.slow
def test_same_config_and_seed_give_identical_bytes(tmp_path, cfg):
    train.run(cfg, "attention", 3, tmp_path / "a", progress=False)
    train.run(cfg, "attention", 3, tmp_path / "b", progress=False)
    train.run(cfg, "attention", 4, tmp_path / "c", progress=False)
    for name in ("episodes.csv", "eval.csv", "diagnostics.csv", "model.pt"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()
    assert (tmp_path / "a" / "episodes.csv").read_bytes() != (tmp_path / "c" / "episodes.csv").read_bytes()


def test_sigkilled_run_resumes_byte_identically(tmp_path, smoke_runs):
    reference = smoke_runs["attention", 0]  # the smoke DAG's run of the same config and seed, never interrupted
    resumed, checkpoint = tmp_path / "resumed", tmp_path / "ck" / "run.pt"
    proc = subprocess.Popen(train_cli(resumed, checkpoint=checkpoint), stderr=subprocess.PIPE)
    deadline = time.monotonic() + 120
    while not checkpoint.exists():
        assert proc.poll() is None, "the run ended before its first checkpoint"
        assert time.monotonic() < deadline
        time.sleep(0.005)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert proc.returncode == -signal.SIGKILL
    assert not (resumed / "episodes.csv").exists(), "a killed run must not leave outputs"

    done = subprocess.run(train_cli(resumed, checkpoint=checkpoint), check=True, capture_output=True, text=True)
    assert json.loads((resumed / "provenance.json").read_text())["resumed_from_episode"] > 0, done.stdout
    for name in ("episodes.csv", "eval.csv"):
        assert (resumed / name).read_bytes() == (reference / name).read_bytes()
    assert not checkpoint.exists(), "a finished run removes its checkpoint"


def test_a_run_trained_here_has_the_bytes_of_the_dag_s(tmp_path, cfg, smoke_runs):
    train.run(cfg, "baseline", 0, tmp_path, progress=False)
    for name in ("episodes.csv", "eval.csv", "diagnostics.csv"):
        assert (tmp_path / name).read_bytes() == (smoke_runs["baseline", 0] / name).read_bytes(), name


def _checkpoint_of(cfg, variant, path: Path) -> None:
    trainer = train.Trainer(cfg, variant, 0)
    trainer.run_episode()
    trainer.save_checkpoint(path)


@pytest.mark.slow
def test_checkpoint_of_another_run_is_refused_and_nothing_is_overwritten(tmp_path, cfg, capsys):
    checkpoint, out = tmp_path / "ck.pt", tmp_path / "out"
    _checkpoint_of(cfg, "baseline", checkpoint)
    out.mkdir()
    (out / "episodes.csv").write_text("precious\n")
    before = checkpoint.read_bytes()
    assert cli.main(train_argv(out, "attention", checkpoint=checkpoint)) == 2
    stderr = capsys.readouterr().err
    assert "variant is 'baseline'" in stderr and "'attention'" in stderr
    assert checkpoint.read_bytes() == before
    assert (out / "episodes.csv").read_text() == "precious\n"

    other = tmp_path / "other.yaml"
    other.write_text("sac: {gamma: 0.9}\n")
    _checkpoint_of(cfg, "attention", checkpoint)
    assert cli.main(train_argv(out, checkpoint=checkpoint, extra=[str(other)])) == 2
    assert "config_hash" in capsys.readouterr().err


def test_corrupt_checkpoint_is_refused(tmp_path, cfg):
    checkpoint = tmp_path / "ck.pt"
    checkpoint.write_bytes(b"not a checkpoint")
    with pytest.raises(CheckpointError, match="unreadable"):
        train.run(cfg, "attention", 0, tmp_path / "out", checkpoint=checkpoint, progress=False)
    assert checkpoint.read_bytes() == b"not a checkpoint"
    assert not (tmp_path / "out").exists()


class PoisonedReward(gym.Wrapper):
    """Returns a NaN reward from the 100th step on, to trip the divergence guard."""

    def __init__(self, env):
        super().__init__(env)
        self.steps = 0

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self.steps += 1
        return obs, (float("nan") if self.steps >= 100 else reward), terminated, truncated, info


def test_non_finite_loss_stops_the_run_and_keeps_the_last_checkpoint(tmp_path, cfg):
    checkpoint = tmp_path / "ck.pt"
    cfg = config.deep_merge(cfg, {"train": {"checkpoint_every": 1}})
    env_factory = lambda: PoisonedReward(MultiUAVEnv(config=cfg["env"]))  # noqa: E731
    with pytest.raises(NonFiniteLoss, match=r"non-finite critic loss .* episode \d+, update round \d+"):
        train.run(cfg, "baseline", 0, tmp_path / "out", checkpoint=checkpoint, env_factory=env_factory, progress=False)
    assert checkpoint.exists()
    assert not (tmp_path / "out" / "episodes.csv").exists()


def test_action_bias_of_the_wrong_length_is_refused(cfg):
    bad = config.deep_merge(cfg, {"exploration": {"action_bias": [0.5]}})
    with pytest.raises(ConfigError, match=r"exploration.action_bias: got \[0.5\] \(length 1\), expected length 2"):
        train.Trainer(bad, "attention", 0)


def test_bad_config_fails_before_any_work(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("sac: {episodes: 0}\n")
    assert cli.main(train_argv(tmp_path / "out", extra=[str(bad)])) == 2
    assert "sac.episodes: got 0, expected a value >= 1" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()
