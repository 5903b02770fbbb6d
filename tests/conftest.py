"""Shared fixtures: real smoke-trained runs (``smoke_runs`` 2 variants x 2 seeds, ``runs`` seed 0 only) and the
real smoke DAG run once in a copy of the repository (``smoke_dag``), with the helpers that drive snakemake."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from replication import config
from replication.learn import train

ROOT = Path(__file__).resolve().parent.parent
SMOKE_CONFIGS = [str(ROOT / "config.yaml"), str(ROOT / "tests" / "smoke.yaml")]
SMOKE_RUN_VARIANTS = ("attention", "baseline")
SMOKE_RUN_SEEDS = (0, 1)


@pytest.fixture(scope="session")
def smoke_cfg():
    """The merged smoke configuration (config.yaml + tests/smoke.yaml)."""
    return config.load(SMOKE_CONFIGS)


@pytest.fixture(scope="session")
def smoke_runs(tmp_path_factory, smoke_cfg):
    """Run directories of real smoke training, 2 variants x 2 seeds, trained once per session.

    They live in ``<basetemp>/smoke_runs/<variant>/seed<seed>``, the layout other test modules use for their
    seed-0 runs, so a run already trained there (same config, same seed, same bytes) is reused.
    Returns ``{(variant, seed): run_dir}``.
    """
    return {(v, s): _trained(tmp_path_factory, smoke_cfg, v, s) for v in SMOKE_RUN_VARIANTS for s in SMOKE_RUN_SEEDS}


@pytest.fixture(scope="session")
def runs(tmp_path_factory, smoke_cfg):
    """One smoke-trained seed-0 run per variant, ``{variant: run_dir}``, for the recording and figure tests."""
    return {v: _trained(tmp_path_factory, smoke_cfg, v, 0) for v in SMOKE_RUN_VARIANTS}


def _trained(tmp_path_factory, cfg, variant: str, seed: int) -> Path:
    """``<basetemp>/smoke_runs/<variant>/seed<seed>``, trained on first use in this session."""
    run_dir = tmp_path_factory.getbasetemp() / "smoke_runs" / variant / f"seed{seed}"
    if not (run_dir / "provenance.json").exists():  # each file atomic, this one last: present = complete
        train.run(cfg, variant, seed, run_dir, progress=False)
    return run_dir


def copy_repo(dest: Path) -> Path:
    """The tracked and untracked-but-not-ignored files of the repository, as a fresh checkout would have them."""
    listed = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    for name in listed:
        if (ROOT / name).is_file():
            (dest / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, dest / name)
    return dest


def tree_bytes(root: Path) -> dict[str, bytes]:
    """Every file under root (subfolders included), by relative path, with its bytes."""
    return {str(p.relative_to(root)): p.read_bytes() for p in root.rglob("*") if p.is_file()}


def snakemake(repo: Path, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    cmd = [sys.executable, "-m", "snakemake", *args]
    env = {**os.environ, "PYTHONPATH": str(repo)}  # the copy's package, not the installed one
    result = subprocess.run(cmd, cwd=repo, capture_output=True, text=True, env=env)
    if check and result.returncode != 0:
        pytest.fail(f"snakemake {' '.join(args)} failed:\n{result.stdout[-3000:]}\n{result.stderr[-3000:]}")
    return result


@pytest.fixture(scope="session")
def smoke_dag(tmp_path_factory):
    """Run the smoke DAG from scratch in a copy of the repository; return the copy."""
    repo = copy_repo(tmp_path_factory.mktemp("repo"))
    snakemake(repo, "-j2", "--configfile", "tests/smoke.yaml")
    return repo
