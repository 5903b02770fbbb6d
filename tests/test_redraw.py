"""Redraw without training: every committed figure has its source data beside it and is what that data draws, a
changed plotted value is caught naming its figure (drawn in parallel workers too), and `snakemake redraw` runs with no
runs present."""

import functools
import shutil
import subprocess
import sys
import types

import pandas as pd
import pytest
from conftest import ROOT, copy_repo, snakemake

from replication import redraw_record
from replication.commands import redraw

SMOKE_FIGURES = "results/smoke/figures"


def _redraw(*args, cwd=ROOT) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "replication", "redraw", *args], cwd=cwd, capture_output=True, text=True
    )


@pytest.mark.slow
def test_every_committed_figure_is_what_its_source_draws():
    """Drawn again where the committed record (figures/redrawn.sha256) does not vouch for a figure, and one of each
    kind always; vouched for by the record elsewhere (test_the_record_... below proves that this is exact)."""
    drawable = redraw.survey(ROOT / "figures")  # refuses, naming it, a figure without its source data
    assert len(drawable) > 250, "every study's figures"
    result = _redraw("--check", "figures")
    assert result.returncode == 0, (
        f"stale figures (their committed bytes are not what their source data draws):\n{result.stdout}"
    )
    assert f"checked {len(drawable)} figure(s): 0 differ" in result.stdout


@pytest.mark.slow
def test_snakemake_redraw_draws_with_no_runs_present_and_records_what_it_drew(tmp_path):
    """In a copy without results: a stale figure is drawn again to the byte, the rest as the record vouches."""
    repo = copy_repo(tmp_path)  # no results/ in the copy: nothing trained
    kept = repo / "figures" / "competent"
    for path in (repo / "figures").iterdir():
        if path not in (kept, repo / "figures" / redraw_record.FILE_NAME):
            shutil.rmtree(path) if path.is_dir() else path.unlink()
    (kept / "diagnostics.svg").write_bytes(b"stale")
    snakemake(repo, "-j2", "redraw")
    figures = redraw.survey(kept)
    for png in figures:
        for path in (png, png.with_suffix(".svg")):
            assert path.read_bytes() == (ROOT / path.relative_to(repo)).read_bytes(), path
    keys, entries = redraw_record.read(repo / "figures")
    assert keys == {png.stem: redraw._kind_key(png.stem) for png in figures}
    assert sorted(entries) == [f"./competent/{png.name}" for png in figures]
    log = (repo / "results" / "logs" / "redraw.log").read_text()
    assert f"{len(figures)} figure(s) as their source data draws them: {len(figures)} drawn" in log, (
        "one of each kind, and the stale one, is all of them here"
    )


def _figures_with_a_record(tmp_path):
    """a/ and b/ (other source data), each with fig3_reward and fig4_steps, redrawn here with their record."""
    for folder, study in (("a", "competent"), ("b", "learned")):
        (tmp_path / folder).mkdir()
        for stem in ("fig3_reward", "fig4_steps"):
            for suffix in (".png", ".svg", ".source.csv"):
                shutil.copy(ROOT / "figures" / study / f"{stem}{suffix}", tmp_path / folder / f"{stem}{suffix}")
    figures = redraw.survey(tmp_path)
    assert redraw.redraw(figures, record=tmp_path) == (4, 0), "every figure drawn; the committed bytes are its own"
    return figures


def test_the_record_spares_only_what_it_still_describes_and_only_where_a_drawn_figure_bears_it_out(tmp_path):
    figures = _figures_with_a_record(tmp_path)
    a_curve, a_steps, b_curve, b_steps = figures
    assert (a_curve, b_steps) == (tmp_path / "a" / "fig3_reward.png", tmp_path / "b" / "fig4_steps.png")
    assert redraw.check(figures, record=tmp_path) == ([], 2), "one of each kind drawn, b's vouched for by the record"
    committed = b_curve.read_bytes()
    b_curve.write_bytes(committed + b"stale")
    assert redraw.check(figures, record=tmp_path) == ([b_curve], 3), "a stale file: drawn, and named"
    assert redraw.redraw(figures, record=tmp_path) == (3, 1), "... and written back, alone"
    assert b_curve.read_bytes() == committed
    source = tmp_path / "b" / "fig3_reward.source.csv"
    table = pd.read_csv(source, keep_default_na=False, na_values=[""])
    table.loc[table.index[table["element"] == "curve"][0], "y"] += 5.0
    source.write_text(table.to_csv(index=False, lineterminator="\n"))
    assert redraw.check(figures, record=tmp_path) == ([b_curve, b_curve.with_suffix(".svg")], 3), "new source: drawn"
    assert redraw.check(figures) == ([b_curve, b_curve.with_suffix(".svg")], 4), "no record: every figure drawn"


def test_a_change_to_one_kind_s_drawing_code_draws_that_kind_alone(tmp_path, monkeypatch):
    figures = _figures_with_a_record(tmp_path)
    curve_modules = redraw._kinds()["fig3_reward"].modules
    real = redraw_record.code_key
    monkeypatch.setattr(redraw_record, "code_key", lambda roots: "changed" if roots == curve_modules else real(roots))
    assert redraw.check(figures, record=tmp_path) == ([], 4), "fig3_reward and fig4_steps both draw with curves.py"
    monkeypatch.setattr(redraw, "_kind_key", lambda stem: "changed" if stem == "fig4_steps" else real(curve_modules))
    assert redraw.check(figures, record=tmp_path) == ([], 3), "both fig4_steps, and fig3_reward's witness"
    assert redraw.redraw(figures, record=tmp_path) == (3, 0)
    assert redraw_record.read(tmp_path)[0] == {"fig3_reward": real(curve_modules), "fig4_steps": "changed"}
    assert redraw.check(figures, record=tmp_path) == ([], 2), "the record rewritten: one of each kind again"


def test_a_record_this_machine_does_not_bear_out_or_of_other_code_spares_nothing(tmp_path, monkeypatch):
    figures = _figures_with_a_record(tmp_path)
    record = tmp_path / redraw_record.FILE_NAME
    text = record.read_text()
    keys, entries = redraw_record.read(tmp_path)
    witness = entries["./a/fig3_reward.png"]
    record.write_text(text.replace(witness.png, "0" * 64))  # a/fig3_reward drew other bytes on the record's machine
    (tmp_path / "b" / "fig4_steps.png").write_bytes(b"stale")
    assert redraw.check(figures, record=tmp_path) == ([tmp_path / "b" / "fig4_steps.png"], 4)
    record.write_text(text)
    monkeypatch.setattr(redraw_record, "code_key", lambda roots: "other drawing code")
    assert redraw.check(figures, record=tmp_path) == ([tmp_path / "b" / "fig4_steps.png"], 4)
    assert redraw.redraw(figures, record=tmp_path, everything=True) == (4, 1)


def _modules_reached(function) -> set[str]:
    """The ``replication`` modules ``function`` reaches: its own, those its closure and globals name, and those of
    the ``replication`` functions (and partials) it reaches so."""
    reached, todo, seen = set(), [function], set()
    while todo:
        value = todo.pop()
        if id(value) in seen:
            continue
        seen.add(id(value))
        if isinstance(value, types.ModuleType):
            reached.add(value.__name__)
        elif isinstance(value, functools.partial):
            todo += [value.func, *value.args, *value.keywords.values()]
        elif isinstance(value, types.FunctionType) and value.__module__.startswith("replication"):
            reached.add(value.__module__)
            todo += [cell.cell_contents for cell in value.__closure__ or ()]
            todo += [value.__globals__[name] for name in value.__code__.co_names if name in value.__globals__]
    return {name for name in reached if name.startswith("replication")}


def test_each_kind_s_key_covers_every_replication_module_its_drawing_can_import():
    for stem, kind in redraw._kinds().items():
        modules = redraw_record.keyed_modules(kind.modules)
        reached = _modules_reached(kind.draw)
        assert reached and reached <= set(modules), (stem, reached - set(modules))
        assert {"replication", "replication.outputs", redraw_record.KIND_TABLE} <= set(modules)
        assert all(path.is_file() for path in modules.values())
    curves_code = redraw_record.drawing_modules(redraw._kinds()["fig3_reward"].modules)
    episode_code = redraw_record.drawing_modules(redraw._kinds()["fig1_episode"].modules)
    assert {"replication.analysis.curves", "replication.source_data"} <= set(curves_code)
    assert "replication.learn.train" not in curves_code, "a change to training leaves the curves' record standing"
    assert "replication.learn.train" in episode_code, "the episode figures' module rolls policies: it imports it"
    assert "replication.commands.train" not in set(curves_code) | set(episode_code), "only what the redraw imports"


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
    assert redraw.check(figures, jobs=2) == ([stale], 3)
    assert redraw.redraw(figures, jobs=2) == (3, 1)
    assert stale.read_bytes() == (ROOT / "figures" / "competent" / "fig3_reward.png").read_bytes()
    assert redraw.check(figures, jobs=2) == ([], 3)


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
