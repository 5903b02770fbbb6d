"""Shared fixtures. ``smoke_runs``: real smoke-trained runs for the analysis tests (aggregate onwards)."""

from pathlib import Path

import pytest

from replication import config, train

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
    base = tmp_path_factory.getbasetemp() / "smoke_runs"
    out = {}
    for variant in SMOKE_RUN_VARIANTS:
        for seed in SMOKE_RUN_SEEDS:
            run_dir = base / variant / f"seed{seed}"
            if not (run_dir / "provenance.json").exists():  # each file atomic, this one last: present = complete
                train.run(smoke_cfg, variant, seed, run_dir, progress=False)
            out[variant, seed] = run_dir
    return out
