"""Redraw without training: every committed figure has its source data beside it and is what that data draws, a
changed plotted value is caught naming its figure (drawn in parallel workers too), and `snakemake redraw` runs with no
runs present."""

import shutil
import subprocess
import sys

import pandas as pd
import pytest
from conftest import ROOT, copy_repo, snakemake

from replication.commands import redraw

SMOKE_FIGURES = "results/smoke/figures"


def _redraw(*args, cwd=ROOT) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "replication", "redraw", *args], cwd=cwd, capture_output=True, text=True
    )


@pytest.mark.slow
def test_every_committed_figure_is_what_its_source_draws(tmp_path):
    repo = copy_repo(tmp_path)
    snakemake(repo, "-j2", "redraw")  # no results/ in the copy: nothing trained
    drawable = redraw.survey(ROOT / "figures")  # refuses, naming it, a figure without its source data
    assert len(drawable) > 250, "every study's figures"
    changed = [
        str(png.relative_to(ROOT))
        for png in drawable
        for path in (png, png.with_suffix(".svg"))
        if (repo / path.relative_to(ROOT)).read_bytes() != path.read_bytes()
    ]
    assert changed == [], f"stale figures (their committed bytes are not what their source data draws): {changed}"


@pytest.mark.slow
def test_every_figure_kind_of_the_smoke_dag_redraws_from_its_source_byte_for_byte(smoke_dag):
    result = _redraw("--check", SMOKE_FIGURES, cwd=smoke_dag)
    assert result.returncode == 0, result.stdout + result.stderr
    kinds = {png.stem for png in redraw.survey(smoke_dag / SMOKE_FIGURES)}
    assert kinds == {"fig3_reward", "fig4_steps", "success_rate", "diagnostics", "fig1_episode", "attention_weights"}


@pytest.mark.slow
def test_a_changed_plotted_value_is_caught_naming_its_figure(smoke_dag, tmp_path):
    figures = tmp_path / "figures"
    shutil.copytree(smoke_dag / SMOKE_FIGURES, figures)
    source = figures / "fig3_reward.source.csv"
    table = pd.read_csv(source, keep_default_na=False, na_values=[""])
    points = table.index[table["element"] == "curve"]
    table.loc[points[0], "y"] += 5.0
    source.write_text(table.to_csv(index=False, lineterminator="\n"))
    result = _redraw("--check", str(figures))
    assert result.returncode == 1
    assert f"differs from what its source data draws: {figures / 'fig3_reward.png'}" in result.stdout
    assert result.stdout.count("differs from") == 2, "its PNG and SVG, and no other figure"


def test_in_workers_a_stale_copy_of_a_figure_drawn_once_is_named_and_redrawn_to_the_byte(tmp_path):
    """Two workers, and a figure whose source data another figure of its kind has (drawn once for both)."""
    for folder, stems in (("a", ("fig3_reward", "fig4_steps")), ("b", ("fig3_reward",))):
        (tmp_path / folder).mkdir()
        for stem in stems:
            for suffix in (".png", ".svg", ".source.csv"):
                shutil.copy(ROOT / "figures" / "competent" / f"{stem}{suffix}", tmp_path / folder / f"{stem}{suffix}")
    stale = tmp_path / "b" / "fig3_reward.png"
    stale.write_bytes(stale.read_bytes() + b"stale")
    figures = redraw.survey(tmp_path)
    assert redraw.check(figures, jobs=2) == [stale]
    redraw.redraw(figures, jobs=2)
    assert stale.read_bytes() == (ROOT / "figures" / "competent" / "fig3_reward.png").read_bytes()
    assert redraw.check(figures, jobs=2) == []


@pytest.mark.slow
def test_a_folder_without_source_data_and_a_bad_source_file_are_refused_in_one_line(tmp_path):
    (tmp_path / "old").mkdir()
    shutil.copy(ROOT / "figures" / "competent" / "fig3_reward.png", tmp_path / "old" / "fig3_reward.png")
    result = _redraw(str(tmp_path / "old"))
    assert result.returncode != 0
    assert f"1 figure(s) without source data beside them: {tmp_path / 'old' / 'fig3_reward.png'}" in result.stderr
    (tmp_path / "old" / "fig3_reward.source.csv").write_text("element,name\ncurve,baseline\n")
    result = _redraw(str(tmp_path / "old"))
    assert result.returncode != 0
    assert "columns element, name, expected element, name, x, y, low, high, n" in result.stderr


def test_source_data_reads_back_the_very_floats_it_wrote(tmp_path):
    import numpy as np

    from replication import source_data

    values = np.random.default_rng(0).normal(size=5000) * 10.0 ** np.random.default_rng(1).integers(-8, 8, 5000)
    frame = pd.DataFrame({"name": ["a"] * 5000, "y": values})
    source_data.write(frame, tmp_path / "f.source.csv")
    back = source_data.read(tmp_path / "f.source.csv", ["name", "y"])
    assert (back["y"].to_numpy() == values).all()
