"""Where a run ran: the machine, the packages and the code's git state, written as a run's provenance.json.

Our training runs, the stable-baselines3 peer and the imitation reference all record the same fields, so one
module holds them.
"""

from __future__ import annotations

import json
import platform
import subprocess
from collections.abc import Mapping
from importlib import metadata
from pathlib import Path

import torch

from replication import numeric_profile
from replication.contracts import PROVENANCE_FILE
from replication.outputs import write_text


def write_provenance(out_dir: Path, provenance: Mapping) -> None:
    """A run's provenance.json (ours, a peer's or the imitation's), written atomically with sorted keys."""
    write_text(Path(out_dir) / PROVENANCE_FILE, json.dumps(provenance, indent=1, sort_keys=True) + "\n")


def machine_provenance(extra_packages: tuple[str, ...] = ()) -> dict:
    """Where a run ran: git state, package versions, Python, CPU and torch threads (provenance.json's fields)."""
    commit, dirty = _git_state()
    packages = ("torch", "numpy", "gymnasium", "pandas", "replication", *extra_packages)
    return {
        "git_commit": commit,
        "git_dirty": dirty,
        "packages": {p: _version(p) for p in packages},
        "python": platform.python_version(),
        "cpu": _cpu_name(),
        "cpu_capability": torch.backends.cpu.get_cpu_capability(),
        "torch_threads": torch.get_num_threads(),
        "numeric_profile": numeric_profile.in_effect(),
    }


def _version(package: str) -> str | None:
    try:
        return metadata.version(package)
    except metadata.PackageNotFoundError:
        return None


def _cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _git_state() -> tuple[str | None, bool | None]:
    root = Path(__file__).resolve().parents[1]  # the repository of an editable install
    try:
        commit = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, check=True
        ).stdout.strip()
        status = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"], cwd=root, capture_output=True, text=True
        ).stdout
        return commit, bool(status.strip())
    except (OSError, subprocess.CalledProcessError):
        return None, None
