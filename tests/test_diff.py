"""``diff A [B]``: on two commits of a temporary git repository, the verdicts that moved come first, every changed
number is listed old -> new, a changed PNG gets its old | new | difference image, and a CI gate can fail on it."""

import shutil
import subprocess
import sys

import pandas as pd
import pytest
from conftest import ROOT

pytestmark = pytest.mark.skipif(shutil.which("git") is None, reason="diff reads git revisions")


def _git(repo, *args):
    subprocess.run(["git", *args], cwd=repo, check=True, capture_output=True)


def _diff(repo, *args):
    cmd = [sys.executable, "-m", "replication", "diff", *args, "--out", "results/diff"]
    return subprocess.run(cmd, cwd=repo, capture_output=True, text=True)


@pytest.fixture
def repo(tmp_path):
    """Two commits of a figures folder: the second moves one verdict, one number and the forest plot's pixels."""
    repo = tmp_path / "repo"
    (repo / "figures").mkdir(parents=True)
    _git(repo, "init", "-q")
    claims = pd.read_csv(ROOT / "figures" / "claims.csv")
    claims.to_csv(repo / "figures" / "claims.csv", index=False)
    shutil.copy(ROOT / "figures" / "table1_results.csv", repo / "figures" / "table1_results.csv")
    shutil.copy(ROOT / "figures" / "verdicts.png", repo / "figures" / "verdicts.png")
    _git(repo, "add", "-A")
    _git(repo, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-q", "-m", "old")
    claims.loc[0, "verdict"] = "supported" if claims.loc[0, "verdict"] != "supported" else "inconclusive"
    claims.loc[0, "difference"] += 1.0
    claims.to_csv(repo / "figures" / "claims.csv", index=False)
    shutil.copy(ROOT / "figures" / "fig3_reward.png", repo / "figures" / "verdicts.png")
    _git(repo, "add", "-A")
    _git(repo, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-q", "-m", "new")
    return repo


@pytest.mark.slow
def test_diff_lists_the_moved_verdict_first_then_every_changed_number_and_figure(repo):
    result = _diff(repo, "HEAD~1", "HEAD")
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith("1 verdict(s) moved, 1 number(s) changed, 1 figure(s) changed")
    report = (repo / "results/diff/report.md").read_text()
    claim = pd.read_csv(ROOT / "figures" / "claims.csv").loc[0]
    assert (
        report.index("## Verdicts that moved") < report.index("## By folder") < report.index("## Numbers that changed")
    )
    assert "| figures | 1 | 1 | 1 |" in report, "the folder's verdict, number and figure counted"
    assert f"| figures/claims.csv | {claim['id']} | {claim['verdict']} | **" in report
    assert f"| figures/claims.csv | {claim['id']} | difference | {claim['difference']:.6g} |" in report
    assert (repo / "results/diff/images/figures/verdicts.png").stat().st_size > 10_000
    assert _diff(repo, "HEAD~1", "HEAD", "--fail-on-verdict").returncode == 1
    assert _diff(repo, "HEAD", "--fail-on-verdict").returncode == 0, "B defaults to the work tree, here HEAD's"


@pytest.mark.slow
def test_a_tolerance_hides_small_changes_and_a_bad_revision_is_one_line(repo):
    assert "0 number(s) changed" in _diff(repo, "HEAD~1", "HEAD", "--tolerance", "2").stdout
    result = _diff(repo, "no-such-rev")
    assert result.returncode == 2 and result.stderr.strip().startswith("error: no-such-rev: neither a folder nor")


def _curve_source(shift: float) -> pd.DataFrame:
    """A success-rate figure's source data: the settings rows and one attention curve of four bins."""
    from replication.analysis import curves

    rows = [{"element": "setting", "name": n, "y": v} for n, v in zip(curves.SETTINGS, (40, 10, 100), strict=True)]
    rows += [
        {
            "element": "curve",
            "name": "attention",
            "x": x,
            "y": y + shift,
            "low": y + shift - 0.1,
            "high": y + shift + 0.1,
            "n": 2,
        }
        for x, y in zip((10, 20, 30, 40), (0.2, 0.4, 0.5, 0.6), strict=True)
    ]
    return pd.DataFrame(rows, columns=curves.SOURCE_COLUMNS)


@pytest.mark.slow
def test_a_changed_curve_figure_is_drawn_over_its_old_source_data_in_grey(tmp_path):
    import numpy as np
    from PIL import Image

    from replication import source_data
    from replication.analysis import curves
    from replication.outputs import save_figure

    repo = tmp_path / "repo"
    folder = repo / "figures" / "study"
    folder.mkdir(parents=True)
    _git(repo, "init", "-q")
    for message, shift in (("old", 0.0), ("new", 0.3)):
        source = _curve_source(shift)
        source_data.write(source, folder / "success_rate.source.csv")
        save_figure(curves.draw(source, "success"), folder / "success_rate.png", None)
        _git(repo, "add", "-A")
        _git(repo, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-q", "-m", message)
    result = _diff(repo, "HEAD~1", "HEAD")
    assert result.returncode == 0, result.stderr
    assert "0 number(s) changed, 1 figure(s) changed" in result.stdout, "source data shows as the figure, not numbers"
    report = (repo / "results/diff/report.md").read_text()
    assert "`figures/study/success_rate.png`: new over HEAD~1 (grey)" in report
    overlay = np.asarray(Image.open(repo / "results/diff/images/figures/study/success_rate.png").convert("RGB"))
    plain = np.asarray(Image.open(folder / "success_rate.png").convert("RGB"))
    grey = np.all(overlay == 153, axis=2).sum()  # matplotlib's "0.6"
    assert overlay.shape == plain.shape and grey > 100 and grey > 10 * np.all(plain == 153, axis=2).sum()


def test_rows_whose_key_cell_is_empty_are_still_matched():
    from replication.analysis import table_diff

    old = pd.DataFrame({"policy": ["straight", None], "success": [0.5, 0.9]})
    new = pd.DataFrame({"policy": ["straight", None], "success": [0.5, 0.8]})
    numbers = table_diff.compare("t.csv", old, new)["numbers"]
    assert numbers[["row", "old", "new"]].values.tolist() == [["", 0.9, 0.8]]
