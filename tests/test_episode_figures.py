"""``episode-figure`` (Fig. 1) and ``attention-figure``: real smoke-trained runs, byte-identical reruns."""

import struct
from pathlib import Path

import numpy as np
import pytest

from replication import cli, config
from replication.episodes import figures as episode_figures
from replication.episodes import traces
from replication.errors import ModelError
from replication.learn import train
from replication.world.rendering import UAV_COLORS

ROOT = Path(__file__).resolve().parent.parent
SMOKE = [str(ROOT / "config.yaml"), str(ROOT / "tests" / "smoke.yaml")]


@pytest.fixture(scope="module")
def cfg():
    return config.load(SMOKE)


def run_command(argv):
    """``python -m replication ...`` in this process."""
    return cli.main(argv)


def png_size(data: bytes) -> tuple[int, int]:
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", data[16:24])


def png_text_keys(data: bytes) -> list[bytes]:
    keys, pos = [], 8
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos : pos + 4])
        kind = data[pos + 4 : pos + 8]
        if kind in (b"tEXt", b"iTXt", b"zTXt"):
            keys.append(data[pos + 8 : pos + 8 + length].split(b"\0")[0])
        pos += 12 + length
    return keys


@pytest.mark.parametrize("command", ["episode-figure", "attention-figure"])
def test_figures_render_twice_byte_identically(runs, tmp_path, command, capsys):
    outputs = []
    for attempt in ("a", "b"):
        png, svg = tmp_path / attempt / "fig.png", tmp_path / attempt / "fig.svg"
        argv = [command, *sum((["--config", c] for c in SMOKE), []), "--run", str(runs["attention"])]
        assert run_command([*argv, "--out-png", str(png), "--out-svg", str(svg)]) == 0
        outputs.append((png.read_bytes(), svg.read_bytes()))
        assert sorted(p.name for p in png.parent.iterdir()) == ["fig.png", "fig.svg"]  # no temporary files left
    (png_a, svg_a), (png_b, svg_b) = outputs
    assert png_a == png_b
    assert svg_a == svg_b
    width, height = png_size(png_a)
    assert width >= 1000 and height >= 800  # >= 150 dpi on a figure several inches wide
    assert b"Software" not in png_text_keys(png_a)
    assert b"<dc:date>" not in svg_a
    assert f"env seed {train.eval_env_seeds(1)[0]}" in capsys.readouterr().out


def test_episode_figure_shows_the_whole_world_with_y_down_and_every_path(cfg, runs):
    run = traces.load_run(cfg, runs["attention"])
    trace = traces.trace_episode(run.agent, run.env, train.eval_env_seeds(1)[0])
    fig = episode_figures.draw_episode(episode_figures.episode_source(run, trace))
    (ax,) = fig.axes
    assert ax.get_xlim() == (0.0, 800.0)
    assert ax.get_ylim() == (600.0, 0.0)  # y down, as the env draws its frames
    assert ax.get_aspect() == 1.0
    paths = [line for line in ax.get_lines() if len(line.get_xdata()) == trace.steps + 1]
    assert len(paths) == 3
    for i, line in enumerate(paths):
        np.testing.assert_array_equal(np.column_stack(line.get_data()), trace.positions[:, i])
        assert line.get_color() == tuple(c / 255 for c in UAV_COLORS[i])
    discs = [p for p in ax.patches if type(p).__name__ == "Circle"]
    radii = sorted({round(p.radius, 6) for p in discs})
    assert radii == [10.0, 20.0, 40.0]  # UAVs, obstacles, the larger target


def test_episode_index_selects_another_held_out_seed(cfg, runs, tmp_path):
    info = episode_figures.attention_figure(cfg, runs["attention"], tmp_path / "a.png", None, episode=1)
    assert info["env_seed"] == train.eval_env_seeds(2)[1]
    assert info["heads"] == cfg["sac"]["attention_heads"]


def test_attention_figure_refuses_a_baseline_model(cfg, runs, tmp_path, capsys):
    png = tmp_path / "out" / "attention.png"
    argv = ["attention-figure", *sum((["--config", c] for c in SMOKE), []), "--run", str(runs["baseline"])]
    assert run_command([*argv, "--out-png", str(png), "--out-svg", str(png.with_suffix(".svg"))]) == 2
    err = capsys.readouterr().err
    assert "'baseline' model" in err and "no attention weights" in err
    assert not png.parent.exists() or list(png.parent.iterdir()) == []
    with pytest.raises(ModelError, match="attention-variant run"):
        episode_figures.attention_figure(cfg, runs["baseline"], png, None)


def test_episode_figure_of_a_missing_run_fails_clearly(tmp_path, capsys):
    argv = ["episode-figure", *sum((["--config", c] for c in SMOKE), []), "--run", str(tmp_path / "none")]
    assert run_command([*argv, "--out-png", str(tmp_path / "f.png")]) == 2
    assert "model.pt does not exist" in capsys.readouterr().err
    assert not (tmp_path / "f.png").exists()
