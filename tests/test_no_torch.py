"""The analysis layer runs without torch: aggregate, figure, table and claims with torch made unimportable.

Each command runs in a fresh interpreter with an import hook that refuses torch, so any ``import torch``
(direct or through another module) raises ImportError, on real smoke-trained runs (conftest.smoke_runs).
(``sys.modules["torch"] = None`` would not do: scipy takes a ``None`` there for an imported torch.)
The claims command reads the runs too: their provenance.json records the FLOPs of an update round, so the
training-compute claim is judged without torch.
"""

import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parent.parent
SMOKE = ["--config", str(ROOT / "config.yaml"), "--config", str(ROOT / "tests" / "smoke.yaml")]
GUARD = """
import sys


class NoTorch:
    def find_spec(self, name, path=None, target=None):
        if name == "torch" or name.startswith("torch."):
            raise ImportError(f"{name} is blocked: the analysis layer must not import torch")


sys.meta_path.insert(0, NoTorch())
from replication.cli import main

sys.exit(main(sys.argv[1:]))
"""


def without_torch(*argv: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-c", GUARD, *argv], cwd=ROOT, capture_output=True, text=True, env=env)


@pytest.fixture(scope="module")
def tables(smoke_runs, tmp_path_factory):
    out = tmp_path_factory.mktemp("no_torch")
    episodes, evals = out / "episodes.parquet", out / "eval.parquet"
    runs = [str(d) for d in smoke_runs.values()]
    result = without_torch("aggregate", "--runs", *runs, "--episodes-out", str(episodes), "--eval-out", str(evals))
    assert result.returncode == 0, result.stderr
    return episodes, evals


def test_the_guard_blocks_torch(tmp_path):
    result = without_torch("train", *SMOKE, "--variant", "baseline", "--seed", "0", "--out", str(tmp_path / "run"))
    assert result.returncode != 0 and "torch" in result.stderr


@pytest.mark.slow
def test_aggregate_figure_table_and_claims_run_without_torch(tables, smoke_runs, tmp_path):
    episodes, evals = (str(p) for p in tables)
    commands = [
        ["figure", *SMOKE, "--kind", "reward", "--episodes", episodes, "--out-png", str(tmp_path / "f.png")],
        ["table", *SMOKE, "--episodes", episodes, "--eval", evals, "--out-md", str(tmp_path / "t.md")],
        ["claims", *SMOKE, "--episodes", episodes, "--eval", evals, "--claims", str(ROOT / "paper" / "claims.yaml")],
    ]
    commands[2] += ["--runs", *map(str, smoke_runs.values())]  # the compute claim reads the runs' recorded FLOPs
    commands[0] += ["--out-svg", str(tmp_path / "f.svg")]
    commands[1] += ["--out-csv", str(tmp_path / "t.csv")]
    commands[2] += ["--out-md", str(tmp_path / "c.md"), "--out-csv", str(tmp_path / "c.csv")]
    for argv in commands:
        result = without_torch(*argv)
        assert result.returncode == 0, f"{argv[0]}: {result.stderr}"
    for name in ("f.png", "f.svg", "t.md", "t.csv", "c.md", "c.csv"):
        assert (tmp_path / name).stat().st_size > 0, name
    compute_claims = pd.read_csv(tmp_path / "c.csv").query("metric == 'train_gflop'")
    assert len(compute_claims) and (compute_claims["verdict"] != "not checked").all()


@pytest.mark.slow  # a command in its own process
def test_the_redraw_draws_the_episode_figures_without_torch(tmp_path):
    """The redraw needs only the source data and matplotlib: it loads every kind's drawing module before it draws,
    and the episode figures' module, which also rolls policies (importing torch inside those functions), draws its
    two kinds here byte for byte."""
    import shutil

    from replication.commands.redraw import _kinds

    for stem in ("fig1_episode", "attention_weights"):
        (tmp_path / stem).mkdir()
        for name in (f"{stem}.png", f"{stem}.svg", _kinds()[stem].source):
            shutil.copy(ROOT / "figures" / name, tmp_path / stem / name)
    result = without_torch("redraw", "--check", "--all", str(tmp_path))
    assert result.returncode == 0, result.stderr + result.stdout
    assert "checked 2 figure(s): 0 differ" in result.stdout
