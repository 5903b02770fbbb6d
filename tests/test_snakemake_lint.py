"""`snakemake --lint` finds nothing in the workflow but the one lint it declines: a conda environment or
container per rule (the jobs run in the one environment `constraints.txt` pins)."""

import re

import pytest
from conftest import copy_repo, snakemake

DECLINED = "Specify a conda environment or container for each rule."


@pytest.mark.slow
@pytest.mark.parametrize("overlay", [[], ["--configfile", "paper/scaling.yaml"], ["--configfile", "tests/smoke.yaml"]])
def test_snakemake_lint_reports_only_the_declined_conda_lint(tmp_path, overlay):
    result = snakemake(copy_repo(tmp_path), "--lint", *overlay, check=False)
    text = result.stdout + result.stderr
    lints = re.findall(r"^\s+\* (.+?):?$", text, re.M)
    assert lints, "snakemake --lint printed no lints at all: its output format changed"
    assert set(lints) == {DECLINED.rstrip(":")}, sorted(set(lints) - {DECLINED})
    assert "localrules directive specifies rules that are not present" not in text
