"""Is the learner the limit? The peer (stable-baselines3's SAC, centralised) and the imitation reference, for real:
the paper's values reach SB3 key by key, the peer sees exactly our actor's rows, a short peer run writes files our
readers accept, and our actor's network fitted to the scripted controller flies far better than random."""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import torch
from conftest import built_once

from replication import cli, config
from replication.analysis import aggregate, curves, peers, verdicts
from replication.contracts import FINAL_EVAL_COLUMNS, PEER_LEARNERS
from replication.episodes import evaluation
from replication.errors import ConfigError
from replication.learn import imitation
from replication.learn.seeding import derive_seed
from replication.peers import sb3_sac
from replication.world.env import MultiUAVEnv

ROOT = Path(__file__).resolve().parent.parent
SMOKE = ["--config", str(ROOT / "config.yaml"), "--config", str(ROOT / "tests" / "smoke.yaml")]
PEER_STEPS = 300  # a few hundred env steps: past the smoke warm-up (60), so SB3 makes real gradient steps


@pytest.fixture(scope="session")
def peer_run(tmp_path_factory, worker_id):
    """A real sb3_sac run on the smoke config through the CLI, made once for every xdist worker. Read-only."""

    def build(folder: Path) -> None:
        argv = ["peer", *SMOKE, "--learner", "sb3_sac", "--seed", "0", "--env-steps", str(PEER_STEPS)]
        assert cli.main([*argv, "--out", str(folder / "sb3_sac" / "seed0")]) == 0

    return built_once(tmp_path_factory, worker_id, "peer_run", build) / "sb3_sac" / "seed0"


@pytest.mark.parametrize("learner", PEER_LEARNERS)
def test_the_paper_values_reach_sb3_key_by_key(learner):
    cfg = config.load([ROOT / "config.yaml"])
    sac = cfg["sac"]
    args = sb3_sac.sb3_arguments(cfg, learner)
    assert args == {
        "learning_rate": sac["actor_lr"],
        "batch_size": sac["batch_size"],
        "gamma": sac["gamma"],
        "tau": sac["tau"],
        "buffer_size": sac["buffer_size"],
        "learning_starts": sac["warmup_steps"],
        "train_freq": sac["update_every"],
        "gradient_steps": sac["critic_updates"],
        "ent_coef": sac["alpha"] if learner == "sb3_sac" else "auto",
        "policy_kwargs": {"net_arch": sac["hidden_sizes"]},
    }
    assert (sac["actor_lr"], sac["critic_lr"], sac["batch_size"], sac["gamma"], sac["tau"]) == (
        3e-4,
        3e-4,
        128,
        0.98,
        0.01,
    )
    assert (sac["buffer_size"], sac["warmup_steps"], sac["alpha"], sac["hidden_sizes"]) == (
        500000,
        500,
        0.2,
        [256, 256],
    )
    assert sac["update_every"] == sac["critic_updates"] == sac["actor_updates"] == 1, "one gradient step per env step"


def test_sb3_holds_the_mapped_values_once_built():
    from stable_baselines3 import SAC

    cfg = config.load([ROOT / "config.yaml"])
    env = sb3_sac.Centralised(MultiUAVEnv(config=cfg["env"]), cfg["sac"]["reward_scale"], seed=0)
    model = SAC("MlpPolicy", env, device="cpu", seed=0, **sb3_sac.sb3_arguments(cfg, "sb3_sac"))
    assert (model.learning_rate, model.batch_size, model.gamma, model.tau) == (3e-4, 128, 0.98, 0.01)
    assert (model.buffer_size, model.learning_starts, model.gradient_steps) == (500000, 500, 1)
    assert model.train_freq.frequency == 1 and model.ent_coef_tensor.item() == pytest.approx(0.2)
    hidden = [m.out_features for m in model.actor.latent_pi if isinstance(m, torch.nn.Linear)]
    assert hidden == [256, 256] and model.critic.n_critics == 2


def test_a_config_sb3_cannot_express_is_refused_naming_the_keys():
    cfg = config.load([ROOT / "config.yaml"])
    cfg["sac"]["critic_lr"] = 1e-3
    with pytest.raises(ConfigError, match=r"sac.actor_lr / sac.critic_lr: got 0.0003 and 0.001, expected equal"):
        sb3_sac.sb3_arguments(cfg, "sb3_sac")


def test_a_learner_knob_sb3_has_no_argument_for_is_refused_naming_each_key():
    learned = config.load([ROOT / "config.yaml", ROOT / "paper" / "scenarios" / "learned.yaml"])
    expected = r"sac.actor_gradient = 'own', sac.demonstration_bc = 10, train.demonstrations = 400: .* \('all', 0.0, 0"
    with pytest.raises(ConfigError, match=expected):
        sb3_sac.sb3_arguments(learned, "sb3_sac")
    for overlay in ("competent", "literal"):  # the configurations the committed peer table trained on
        cfg = config.load([ROOT / "config.yaml", ROOT / "paper" / "scenarios" / f"{overlay}.yaml"])
        assert sb3_sac.unexpressed_knobs(cfg) == {}, overlay
    for key, (owner, name) in sb3_sac.UNEXPRESSED.items():  # each names a field of the dataclass its default is in
        assert name in {f.name for f in dataclasses.fields(owner)} and key.endswith(f".{name}"), key


def test_the_peer_sees_exactly_our_actor_s_rows_and_the_scaled_team_reward(smoke_cfg):
    ours, theirs = MultiUAVEnv(config=smoke_cfg["env"]), MultiUAVEnv(config=smoke_cfg["env"])
    peer = sb3_sac.Centralised(theirs, reward_scale=0.25, seed=3)
    flat, _ = peer.reset(seed=12345)  # the caller's seed is ignored: training layouts come from the run's seed
    obs, _ = ours.reset(seed=derive_seed(3, "env", 0))
    rng = np.random.default_rng(0)
    for _ in range(20):
        assert flat.shape == (ours.observation_space.shape[0] * ours.observation_space.shape[1],)
        np.testing.assert_array_equal(flat, obs.reshape(-1))
        joint = rng.uniform(-1, 1, size=ours.action_space.shape).astype(np.float32)
        flat, scaled, done, cut, _ = peer.step(joint.reshape(-1))
        obs, reward, terminated, truncated, _ = ours.step(joint)
        assert scaled == pytest.approx(0.25 * reward) and (done, cut) == (terminated, truncated)
        if terminated or truncated:
            break


@pytest.mark.slow
def test_a_peer_run_writes_files_the_held_out_readers_accept(peer_run, smoke_cfg):
    finals = aggregate.load_final_evals([peer_run])
    assert list(finals.columns) == FINAL_EVAL_COLUMNS and set(finals["variant"]) == {"sb3_sac"}
    assert finals["env_seed"].tolist() == evaluation.held_out_seeds(smoke_cfg["train"]["eval_episodes"])
    provenance = aggregate.read_provenance([peer_run])
    assert provenance.loc[0, "env_steps"] == PEER_STEPS
    assert provenance.loc[0, "update_rounds"] == PEER_STEPS - smoke_cfg["sac"]["warmup_steps"]


@pytest.mark.slow
def test_a_peer_run_is_byte_deterministic(peer_run, tmp_path):
    argv = [
        "peer",
        *SMOKE,
        "--learner",
        "sb3_sac",
        "--seed",
        "0",
        "--env-steps",
        str(PEER_STEPS),
        "--out",
        str(tmp_path),
    ]
    assert cli.main(argv) == 0
    assert (tmp_path / "final_eval.csv").read_bytes() == (peer_run / "final_eval.csv").read_bytes()


def test_the_peer_table_reads_ours_and_the_peer_side_by_side(peer_run, smoke_runs, smoke_cfg):
    ours = [("literal", d) for d in smoke_runs.values()]
    frame = peers.table([*ours, ("literal", peer_run)], smoke_cfg["stats"])
    assert list(frame.columns) == peers.COLUMNS
    assert frame["learner"].tolist() == ["attention", "baseline", "sb3_sac"]
    assert frame["n_seeds"].tolist() == [2, 2, 1]
    row = frame.set_index("learner").loc["sb3_sac"]
    success = (aggregate.load_final_evals([peer_run])["outcome"] == "success").mean()
    assert row["heldout_success"] == pytest.approx(success) and row["env_steps"] == PEER_STEPS
    assert (frame["heldout_success_low"] <= frame["heldout_success"]).all()
    assert "| literal | sb3_sac | 1 |" in peers.to_markdown(frame)


def test_the_peer_level_joins_the_success_curve_and_the_verdicts_row(peer_run, smoke_runs, smoke_cfg, tmp_path):
    frame = peers.table([*(("literal", d) for d in smoke_runs.values()), ("literal", peer_run)], smoke_cfg["stats"])
    table_path = tmp_path / "peer.csv"
    table_path.write_text(peers.to_csv(frame))
    rows = peers.peer_rows(table_path, "literal", PEER_LEARNERS)
    assert rows["learner"].tolist() == ["sb3_sac"] and peers.peer_rows(table_path, "competent", PEER_LEARNERS).empty
    episodes, _ = aggregate.aggregate(list(smoke_runs.values()))
    fig = curves.render(episodes, "success", smoke_cfg["stats"], peers=rows)
    labels = [text.get_text() for text in fig.axes[0].texts]  # the held-out levels are labelled at the right edge
    assert any(label.startswith("SB3 SAC, centralised, alpha 0.2") for label in labels)
    claims = pd.DataFrame(columns=["id", "difference", "ci_low", "ci_high", "verdict", "n_seeds_attention"])
    table = pd.DataFrame(
        [
            {
                "variant": "baseline",
                "metric": "heldout_success_rate",
                "mean": 0.1,
                "ci_low": 0.0,
                "ci_high": 0.2,
                "n_seeds": 2,
            }
        ]
    )
    references = pd.DataFrame(
        [{"policy": "imitation", "success_rate": 0.8}, {"policy": "straight", "success_rate": 0.5}]
    )
    long = verdicts.matrix({"smoke": (claims, table, references, rows)})
    text = long.loc[0, "verdict"]
    assert "imitation=0.8 straight=0.5" in text and f"peers sb3_sac={rows.loc[0, 'heldout_success']:.4g}" in text


def test_imitation_acts_on_each_row_alone(smoke_cfg):
    data = imitation.collect(smoke_cfg, seed=0, samples=50)
    assert data.obs.shape[1:] == MultiUAVEnv(config=smoke_cfg["env"]).observation_space.shape
    actor, loss = imitation.fit(smoke_cfg, data, seed=0, gradient_steps=20)
    assert math.isfinite(loss)
    obs = torch.from_numpy(data.obs[0])
    with torch.no_grad():
        together = actor.deterministic(obs)
        alone = torch.stack([actor.deterministic(row[None])[0] for row in obs])
        swapped = actor.deterministic(obs.flip(0))
    torch.testing.assert_close(together, alone)
    torch.testing.assert_close(swapped, together.flip(0))


@pytest.mark.slow
def test_imitation_on_the_competent_view_flies_far_better_than_random():
    # Measured (60 held-out seeds, hidden 64 x 64, 1000 samples and steps): 0.42-0.45 over training seeds 0 and 1,
    # 0.57 at 2000; random 0.083. The threshold, 0.25, is three times random and well under what was measured.
    cfg = config.load([ROOT / "config.yaml", ROOT / "paper" / "scenarios" / "competent.yaml"])
    cfg["sac"]["hidden_sizes"] = [64, 64]
    torch.set_num_threads(1)
    data = imitation.collect(cfg, seed=0, samples=1000)
    actor, _ = imitation.fit(cfg, data, seed=0, gradient_steps=1000)
    env, seeds = MultiUAVEnv(config=cfg["env"]), evaluation.reference_env_seeds(60)

    def act(obs):
        with torch.no_grad():
            return actor.deterministic(torch.from_numpy(obs)).numpy()

    learned = (evaluation.evaluate(act, env, seeds)["outcome"] == "success").mean()
    random = evaluation.evaluate(evaluation.reference_controllers(cfg)["random"], env, seeds)["outcome"] == "success"
    assert random.mean() < 0.15 and learned >= 0.25, (learned, random.mean())


def test_the_imitation_command_needs_one_budget(tmp_path, capsys):
    argv = ["imitation", *SMOKE, "--seed", "0", "--samples", "10", "--out", str(tmp_path / "x")]
    assert cli.main(argv) == 2
    assert "give either --budget-runs, or both --samples and --gradient-steps" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()
