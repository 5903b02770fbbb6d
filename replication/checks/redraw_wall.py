"""The redraw's wall time as a benchmark number (issue 45), for ``python -m replication bench --walls``.

It times ``python -m replication redraw --check --all`` over the committed figures in a fresh process, from its start to
its exit (interpreter, imports, every figure drawn and compared), as a contributor runs it before a review. It
writes nothing, so it can run on any checkout; a slower redraw shows as a larger number, not a failed test.
"""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

from replication.errors import ReplicationError

DIFFER_STATUS = 1  # redraw --check's exit status when a figure's bytes differ: still a timed, complete run


def redraw_wall(figures: str | Path = "figures") -> tuple[float, str]:
    """Seconds ``redraw --check --all FIGURES`` (every figure drawn, whatever its record says) takes end to end, and
    its summary line ("checked N figure(s): K differ");
    ReplicationError with its output if it could not check (no such folder, a figure without source data)."""
    command = [sys.executable, "-m", "replication", "redraw", "--check", "--all", str(figures)]
    start = time.perf_counter()
    result = subprocess.run(command, capture_output=True, text=True)
    seconds = time.perf_counter() - start
    if result.returncode not in (0, DIFFER_STATUS):
        raise ReplicationError(f"{' '.join(command[1:])} failed: {result.stderr.strip() or result.stdout.strip()}")
    return seconds, result.stdout.strip().splitlines()[-1]
