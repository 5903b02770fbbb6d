"""Shared fixtures: real smoke-trained runs (``smoke_runs`` 2 variants x 2 seeds, ``runs`` seed 0 only)."""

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
