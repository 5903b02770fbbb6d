"""The README's answer reads the committed figures: its table is the regimes' committed held-out success and
verdicts, its verdict matrix is the one figures/verdicts.csv gives, its images (and docs/results.md's) exist, and
its two set-up-and-go commands are the ones CI runs; docs/dag.md's rule graph is the one snakemake draws."""

import re
from pathlib import Path

import pandas as pd
import pytest
import yaml
from conftest import copy_repo, snakemake

from replication import departures
from replication.analysis import verdicts

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text()
RESULTS = ROOT / "docs" / "results.md"


def test_every_image_of_the_readme_and_the_results_page_is_a_committed_small_figure():
    for page in (ROOT / "README.md", RESULTS):
        images = [(page.parent / i).resolve() for i in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", page.read_text())]
        assert images, page
        for image in images:
            assert image.is_file() and image.stat().st_size < 400_000, f"{page.name}: {image}"
    shown = RESULTS.read_text()
    for name in ("fig3_reward.png", "fig4_steps.png", "success_rate.png", "competent/success_rate.png"):
        assert f"../figures/{name}" in shown


def test_the_answer_at_a_glance_is_every_regimes_committed_success_and_verdicts():
    regimes = yaml.safe_load((ROOT / "config.yaml").read_text())["regimes"]
    success = {
        r["name"]: verdicts.success_cell(r["name"], pd.read_csv(ROOT / r["figures"] / "table1_results.csv"))
        for r in regimes
    }
    long = verdicts.read(ROOT / "figures" / "verdicts.csv")
    assert {departures.regime_name(label) for label in long["regime"]} == set(success), "one row per config regime"
    assert verdicts.to_glance_markdown(long, success) in README


def test_the_compact_verdict_matrix_is_figures_verdicts_csv():
    long = pd.read_csv(ROOT / "figures" / "verdicts.csv")
    assert verdicts.to_compact_markdown(long) in README


def test_the_readme_test_command_is_the_one_ci_runs():
    ci = (ROOT / ".ci" / "run").read_text()
    command = re.search(r"python -m pytest[^\n`]*", ci).group(0).replace(" -q", "")
    assert command in README


@pytest.mark.slow
def test_the_rule_graph_of_docs_dag_md_is_the_one_snakemake_draws(tmp_path):
    drawn = snakemake(copy_repo(tmp_path), "--rulegraph", "mermaid-js").stdout
    committed = re.search(r"```mermaid\n(.*?)```", (ROOT / "docs" / "dag.md").read_text(), re.S).group(1)

    # Snakemake lists the edges in no fixed order: compare the nodes in order and the edges as a set.
    def parts(graph: str) -> tuple[list[str], set[str]]:
        lines = graph.splitlines()
        return [x for x in lines if "-->" not in x], {x for x in lines if "-->" in x}

    assert parts(committed) == parts(drawn), "docs/dag.md's graph is stale: paste `snakemake --rulegraph mermaid-js`"
