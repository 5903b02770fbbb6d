"""``record``: .rrd recordings of real smoke-trained runs, read back with rerun's own reader (never by hash)."""

import subprocess
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest
import torch

from replication import cli, config
from replication.episodes import recording as record
from replication.errors import ModelError
from replication.learn import train
from replication.learn.model import load_model
from replication.world import rewards

ROOT = Path(__file__).resolve().parent.parent
SMOKE = [str(ROOT / "config.yaml"), str(ROOT / "tests" / "smoke.yaml")]
EPISODES = 2


@pytest.fixture(scope="module")
def cfg():
    return config.load(SMOKE)


@pytest.fixture(scope="module")
def recordings(cfg, runs, tmp_path_factory):
    out_dir = tmp_path_factory.mktemp("recordings")
    result = {}
    for variant, run_dir in runs.items():
        path = out_dir / f"{variant}_seed0.rrd"
        summary = record.record(cfg, run_dir, path, episodes=EPISODES)
        result[variant] = (path, summary)
    return result


def read_rrd(path):
    """Static entity paths and, per entity on the ``step`` timeline, its rows sorted by step (as python lists)."""
    import rerun.chunk as rc

    reader = rc.RrdReader(path)
    static, temporal = set(), defaultdict(lambda: defaultdict(list))
    for chunk in reader.stream().to_chunks():
        if chunk.is_static:
            static.add(chunk.entity_path)
            continue
        assert "step" in chunk.timeline_names, chunk.entity_path
        for name, values in chunk.to_record_batch().to_pydict().items():
            temporal[chunk.entity_path][name].extend(values)
    rows = {}
    for entity, columns in temporal.items():
        order = np.argsort(columns["step"], kind="stable")
        rows[entity] = {name: [values[k] for k in order] for name, values in columns.items()}
    return reader, static, rows


def rerun_cli_verify(path):
    """``rerun rrd verify FILE`` with the CLI binary that rerun-sdk installs (via ``python -m rerun_cli``)."""
    return subprocess.run(
        [sys.executable, "-m", "rerun_cli", "rrd", "verify", str(path)], capture_output=True, text=True, timeout=120
    )


def reroll(cfg, run_dir, env_seed):
    """The env's own trajectory for a seed: positions (T, N, 2) and team rewards (T,), via train.rollout."""
    env = train.uav_env_factory(cfg)()
    agent = load_model(Path(run_dir) / "model.pt")
    positions, team = [], []

    def on_step(t, obs, action, reward, info):
        positions.append(info["uav_state"][:, :2].copy())
        team.append(reward)

    train.rollout(agent, env, env_seed, on_step)
    return np.array(positions), np.array(team)


@pytest.mark.parametrize("variant", ["attention", "baseline"])
def test_expected_entities_exist(recordings, variant):
    path, summary = recordings[variant]
    _, static, rows = read_rrd(path)
    assert summary["variant"] == variant
    assert len(summary["episodes"]) == EPISODES
    for k in range(EPISODES):
        e = f"/episode_{k}"
        for name in ("boundary", "obstacles", "target", "start"):
            assert f"{e}/world/{name}" in static
        for i in (1, 2, 3):
            for part in ("position", "trail", "heading"):
                assert f"{e}/world/uav_{i}/{part}" in rows
            for term in rewards.TERM_NAMES:
                assert f"{e}/reward/uav_{i}/{term}" in rows
        assert f"{e}/reward/team" in rows
        assert f"{e}/reward/return" in rows
        assert f"{e}/events" in rows
    assert not any(p.startswith(f"/episode_{EPISODES}") for p in [*static, *rows])


@pytest.mark.parametrize("variant", ["attention", "baseline"])
def test_rows_and_positions_match_the_env_trajectory(cfg, runs, recordings, variant):
    path, summary = recordings[variant]
    _, _, rows = read_rrd(path)
    for k, (episode, env_seed) in enumerate(zip(summary["episodes"], train.eval_env_seeds(EPISODES), strict=True)):
        assert episode["env_seed"] == env_seed
        positions, team = reroll(cfg, runs[variant], env_seed)
        steps = len(positions)
        assert episode["steps"] == steps
        for i in range(3):
            logged = rows[f"/episode_{k}/world/uav_{i + 1}/position"]
            assert logged["step"] == list(range(1, steps + 1))
            xy = np.array([p[0] for p in logged["Points2D:positions"]])
            np.testing.assert_allclose(xy, positions[:, i], rtol=0, atol=1e-3)  # stored as float32
            trail = rows[f"/episode_{k}/world/uav_{i + 1}/trail"]["LineStrips2D:strips"]
            assert [len(strip[0]) for strip in trail] == list(range(2, steps + 2))  # s_0..s_t
        team_logged = rows[f"/episode_{k}/reward/team"]
        assert team_logged["step"] == list(range(1, steps + 1))
        np.testing.assert_allclose([v[0] for v in team_logged["Scalars:scalars"]], team, rtol=1e-12)


@pytest.mark.parametrize("variant", ["attention", "baseline"])
def test_attention_entities_exist_exactly_for_the_attention_variant(cfg, runs, recordings, variant):
    path, summary = recordings[variant]
    _, static, rows = read_rrd(path)
    attention_paths = sorted(p for p in [*static, *rows] if "attention" in p)
    if variant == "baseline":
        assert attention_paths == []
        return
    heads = cfg["sac"]["attention_heads"]
    agent = load_model(runs[variant] / "model.pt")
    for k in range(EPISODES):
        steps = summary["episodes"][k]["steps"]
        for h in range(1, heads + 1):
            assert len(rows[f"/episode_{k}/world/attention/head_{h}"]["step"]) == steps
            total = np.zeros((3, steps))
            for i in range(1, 4):
                for j in range(1, 4):
                    entity = f"/episode_{k}/attention/head_{h}/uav_{i}/uav_{j}"
                    if i == j:
                        assert entity not in rows
                        continue
                    values = rows[entity]
                    assert values["step"] == list(range(1, steps + 1))
                    total[i - 1] += [v[0] for v in values["Scalars:scalars"]]
            np.testing.assert_allclose(total, 1.0, atol=1e-5)  # softmax over the other UAVs
        # The first step's weights are the critic's on (o_0, a_1), twin 0.
        env = train.uav_env_factory(cfg)()
        obs, _ = env.reset(seed=summary["episodes"][k]["env_seed"])
        obs_t = torch.from_numpy(obs)[None]
        act = agent.act(obs_t[0], deterministic=True)[None]
        _, weights = agent.critic(obs_t, act, need_weights=True)
        logged = rows[f"/episode_{k}/attention/head_1/uav_1/uav_2"]["Scalars:scalars"][0][0]
        assert logged == pytest.approx(float(weights[0, 0, 0, 0, 1]), abs=1e-6)


def test_events_log_the_outcome(recordings):
    path, summary = recordings["attention"]
    _, _, rows = read_rrd(path)
    for k, episode in enumerate(summary["episodes"]):
        events = rows[f"/episode_{k}/events"]
        texts = [t[0] for t in events["TextLog:text"]]
        assert texts[0].startswith(f"start: env seed {episode['env_seed']}")
        assert events["step"][-1] == episode["steps"]
        assert texts[-1].startswith(f"end: {episode['outcome']} after {episode['steps']} steps")
        if episode["outcome"].startswith("collision"):
            assert any(t.startswith("collision:") for t in texts)
        if episode["outcome"] == "timeout":
            assert any(t.startswith("timeout") for t in texts)


def test_recording_id_is_deterministic_and_a_blueprint_is_stored(cfg, runs, recordings, tmp_path):
    import rerun.chunk as rc

    path, summary = recordings["baseline"]
    reader = rc.RrdReader(path)
    (entry,) = reader.recordings()
    assert entry.recording_id == summary["recording_id"]
    assert entry.application_id == record.APPLICATION_ID
    assert len(reader.blueprints()) == 1
    again = record.record(cfg, runs["baseline"], tmp_path / "again.rrd", episodes=EPISODES)
    assert again["recording_id"] == summary["recording_id"]


@pytest.mark.parametrize("variant", ["attention", "baseline"])
def test_rerun_rrd_verify_accepts_the_file(recordings, variant):
    result = rerun_cli_verify(recordings[variant][0])
    assert result.returncode == 0, result.stdout + result.stderr


def run_command(argv):
    """``python -m replication ...`` in this process (the CLI imports only the module of the command run)."""
    return cli.main(argv)


def test_the_cli_registers_the_commands():
    assert cli.COMMANDS["record"] == "replication.commands.record"
    assert cli.COMMANDS["episode-figure"] == cli.COMMANDS["attention-figure"] == "replication.commands.episode_figures"


def test_record_cli_writes_a_verified_file(runs, tmp_path, capsys):
    out = tmp_path / "recordings" / "attention_seed0.rrd"
    argv = ["record", *sum((["--config", c] for c in SMOKE), []), "--run", str(runs["attention"]), "--out", str(out)]
    assert run_command([*argv, "--episodes", "1", "--variant", "attention"]) == 0
    assert "attention model, 1 episodes" in capsys.readouterr().out
    assert rerun_cli_verify(out).returncode == 0
    assert sorted(p.name for p in out.parent.iterdir()) == [out.name]


def _record_argv(run_dir, out, *extra):
    return ["record", *sum((["--config", c] for c in [*SMOKE, *extra]), []), "--run", str(run_dir), "--out", str(out)]


def _no_files_left(directory: Path):
    return not directory.exists() or list(directory.iterdir()) == []


def test_missing_model_fails_clearly_and_leaves_nothing(tmp_path, capsys):
    out = tmp_path / "out" / "x.rrd"
    assert run_command(_record_argv(tmp_path / "no_run", out)) == 2
    err = capsys.readouterr().err
    assert "error:" in err and "model.pt does not exist" in err
    assert _no_files_left(out.parent)


def test_variant_mismatch_fails_clearly_and_leaves_nothing(runs, tmp_path, capsys):
    out = tmp_path / "out" / "x.rrd"
    assert run_command([*_record_argv(runs["baseline"], out), "--variant", "attention"]) == 2
    err = capsys.readouterr().err
    assert "'baseline' model" in err and "--variant attention" in err
    assert _no_files_left(out.parent)


def test_observation_size_mismatch_names_both_sizes_and_leaves_nothing(cfg, runs, tmp_path, capsys):
    # The run was trained with 5 obstacles (obs size 31); a config with 6 obstacles builds an env with obs size 34.
    extra = tmp_path / "six_obstacles.yaml"
    extra.write_text("env:\n  n_obstacles: 6\n")
    out = tmp_path / "out" / "x.rrd"
    assert run_command(_record_argv(runs["attention"], out, str(extra))) == 2
    err = capsys.readouterr().err
    assert "observations of size 31" in err and "observations of size 34" in err and "n_obstacles=6" in err
    assert _no_files_left(out.parent)
    with pytest.raises(ModelError, match="size 31.*size 34"):
        record.record(config.deep_merge(cfg, {"env": {"n_obstacles": 6}}), runs["attention"], out)
    assert _no_files_left(out.parent)


def test_a_failure_while_logging_leaves_no_partial_file(cfg, runs, tmp_path, monkeypatch):
    def boom(*args, **kwargs):
        raise RuntimeError("disk full")

    monkeypatch.setattr(record, "_log_episode", boom)
    out = tmp_path / "out" / "x.rrd"
    with pytest.raises(RuntimeError, match="disk full"):
        record.record(cfg, runs["attention"], out, episodes=1)
    assert _no_files_left(out.parent)


def test_bad_episode_count_is_refused(cfg, runs, tmp_path):
    with pytest.raises(record.RecordError, match="at least 1"):
        record.record(cfg, runs["attention"], tmp_path / "x.rrd", episodes=0)
    assert not (tmp_path / "x.rrd").exists()


SHOWCASE = ROOT / "figures" / "showcase_attention.rrd"
SHOWCASE_MAX_BYTES = 2_000_000


def test_the_committed_recording_holds_every_entity_the_readme_lists():
    """figures/showcase_attention.rrd (rule showcase): small, two episodes, each with the entities that
    docs/recordings.md lists; the README names the file."""
    assert SHOWCASE.stat().st_size <= SHOWCASE_MAX_BYTES
    readme = (ROOT / "README.md").read_text()
    assert "figures/showcase_attention.rrd" in readme, "the README's rerun section names the committed recording"
    _, static, rows = read_rrd(SHOWCASE)
    entities = {*static, *rows}
    episodes = sorted({p.split("/")[1] for p in entities if p.startswith("/episode_")})
    assert episodes == ["episode_0", "episode_1"]
    heads = config.load([ROOT / "config.yaml"])["sac"]["attention_heads"]
    for e in episodes:
        expected = [f"/{e}/world/{name}" for name in ("boundary", "obstacles", "target", "start")]
        expected += [f"/{e}/world/uav_{i}/{part}" for i in (1, 2, 3) for part in ("position", "trail", "heading")]
        expected += [f"/{e}/world/attention/head_{h}" for h in range(1, heads + 1)]
        expected += [f"/{e}/reward/{name}" for name in ("team", "return")]
        expected += [f"/{e}/reward/uav_{i}/{term}" for i in (1, 2, 3) for term in rewards.TERM_NAMES]
        expected += [
            f"/{e}/attention/head_{h}/uav_{i}/uav_{j}"
            for h in range(1, heads + 1)
            for i in (1, 2, 3)
            for j in (1, 2, 3)
            if i != j
        ]
        expected.append(f"/{e}/events")
        assert sorted(set(expected) - entities) == []
    entity_table = (ROOT / "docs" / "recordings.md").read_text()
    for listed in ("world/uav_<i>/position", "world/attention/head_<h>", "reward/uav_<i>/<term>", "events"):
        assert listed in entity_table
