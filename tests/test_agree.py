"""``agree``: a rerun's tables against the committed ones, within noise or not, with the verdicts that moved."""

import shutil
import subprocess
import sys

import pandas as pd
import pytest
from conftest import ROOT

from replication.analysis import agreement


def _rerun(tmp_path, **changes) -> tuple:
    """A copy of the committed figures/ tables (literal and competent) with ``changes`` applied to the rerun."""
    rerun = tmp_path / "rerun"
    for folder in ("", "competent"):
        (rerun / folder).mkdir(parents=True, exist_ok=True)
        for name in ("table1_results.csv", "reference.csv", "claims.csv"):
            shutil.copy(ROOT / "figures" / folder / name, rerun / folder / name)
    for edit in changes.values():
        edit(rerun)
    return rerun


def _agree(rerun, tmp_path, *extra):
    """``agree`` of ``rerun`` against the committed figures/ (a copy of the folder: a release archive has no git)."""
    committed = tmp_path / "committed"
    if not committed.exists():
        shutil.copytree(ROOT / "figures", committed)
    out = tmp_path / "agree.md"
    cmd = [sys.executable, "-m", "replication", "agree", str(rerun), "--against", str(committed), "--out", str(out)]
    cmd += list(extra)
    return subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True), out


def _shift(folder: str, metric: str, by_ci_widths: float):
    def edit(rerun):
        path = rerun / folder / "table1_results.csv"
        table = pd.read_csv(path)
        row = (table["variant"] == "attention") & (table["metric"] == metric)
        width = float((table.loc[row, "ci_high"] - table.loc[row, "ci_low"]).iloc[0])
        for column in ("mean", "ci_low", "ci_high"):
            table.loc[row, column] += by_ci_widths * width
        table.to_csv(path, index=False)

    return edit


def _flip_verdict(rerun):
    path = rerun / "claims.csv"
    claims = pd.read_csv(path)
    claims.loc[0, "verdict"] = "supported" if claims.loc[0, "verdict"] != "supported" else "inconclusive"
    claims.to_csv(path, index=False)


@pytest.mark.slow
def test_the_committed_tables_agree_with_themselves_and_a_small_shift_stays_within_noise(tmp_path):
    result, out = _agree(_rerun(tmp_path, shift=_shift("", "heldout_success_rate", 0.5)), tmp_path)
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith("AGREES within noise:") and "0 of 32 verdicts differ" in result.stdout
    assert "| figures | attention | heldout_success_rate |" in out.read_text()


@pytest.mark.slow
@pytest.mark.skipif(not (ROOT / ".git").exists(), reason="a release archive has no git revisions to compare with")
def test_a_git_revision_is_the_committed_side_too(tmp_path):
    result, _ = _agree(_rerun(tmp_path), tmp_path, "--against", "HEAD")
    assert result.returncode == 0 and result.stdout.startswith("AGREES within noise:"), result.stderr


@pytest.mark.slow
def test_a_shift_beyond_noise_and_a_moved_verdict_are_named(tmp_path):
    rerun = _rerun(tmp_path, shift=_shift("competent", "heldout_success_rate", 4.0), flip=_flip_verdict)
    result, out = _agree(rerun, tmp_path)
    assert result.stdout.startswith("DOES NOT AGREE:")
    assert "competent/attention/heldout_success_rate" in result.stdout
    claim = pd.read_csv(ROOT / "figures" / "claims.csv").loc[0, "id"]
    assert f"| figures | `{claim}` |" in out.read_text() and "1 of 32 verdicts differ" in result.stdout


@pytest.mark.slow
def test_an_unknown_revision_is_one_line(tmp_path):
    result, _ = _agree(_rerun(tmp_path), tmp_path, "--against", "no-such-revision")
    assert result.returncode == 2
    assert result.stderr.strip() == (f"error: no-such-revision: neither a folder nor a git revision of {ROOT}")


def test_a_metric_disagrees_only_beyond_the_bonferroni_interval_of_its_comparison():
    z95 = agreement.Z95  # a bootstrap CI of +-z95 around a mean of 5 seeds: standard error sqrt(5/4)
    committed = pd.DataFrame(
        {"variant": ["a"] * 3, "metric": list("xyz"), "mean": [0.0] * 3, "ci_low": [-z95] * 3, "ci_high": [z95] * 3}
        | {"n_seeds": [5] * 3}
    )
    means = [0.0, 2.5, 8.0]
    rerun = committed.assign(mean=means, ci_low=[m - z95 for m in means], ci_high=[m + z95 for m in means])
    rows = agreement.with_agreement(agreement.metric_rows("f", committed, rerun))
    se = (2 * 5 / 4) ** 0.5
    assert rows["z"].tolist() == pytest.approx([0.0, 2.5 / se, 8.0 / se])
    assert (rows["df"] == 8).all()
    threshold = agreement.family_t(3, 8)  # Student t, 8 degrees of freedom, 0.05 / 3 two-sided
    assert 2.5 / se < threshold < 8.0 / se
    assert rows["agrees"].tolist() == [True, True, False]
    assert rows["within_committed_ci"].tolist() == [True, False, False]
