"""The test suite's wall time as a benchmark number (issue 45), for ``python -m replication bench --walls``.

It runs the README's test command (``python -m pytest -n 2 --dist worksteal``, read from README.md, so the number is
always that of the command a contributor is told to run) in the checkout's root, in a fresh process, and times it
from start to exit. A slower suite shows as a larger number, not as a failed test; a suite with failures is still
timed, and its summary line says so.
"""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
import time
from pathlib import Path

from replication.errors import ReplicationError

CHECKOUT = Path(__file__).resolve().parents[2]  # replication/checks/ -> the repository's root
README_TEST_COMMAND = re.compile(r"python -m pytest[^\n`]*")
TIMED_STATUSES = (0, 1)  # pytest's exit status when every test ran: all passed, or some failed


def readme_test_command(root: Path = CHECKOUT) -> list[str]:
    """The README's test command as arguments, run by this interpreter; ReplicationError where the README has none
    (an installed package without its checkout)."""
    readme = root / "README.md"
    match = README_TEST_COMMAND.search(readme.read_text()) if readme.is_file() else None
    if match is None or not (root / "tests").is_dir():
        raise ReplicationError(f"{root}: no README test command and tests/ to time (the wall needs a checkout)")
    return [sys.executable, *shlex.split(match.group(0))[1:]]


def suite_wall(root: Path = CHECKOUT, command: list[str] | None = None) -> tuple[float, str]:
    """Seconds the README's test command (or ``command``) takes end to end in ``root``, and pytest's summary line
    ("415 passed, 2 skipped in 239.80s (0:03:59)"); ReplicationError with its output where pytest could not run
    every test (a usage error, an interrupted or empty session)."""
    command = command or readme_test_command(root)
    start = time.perf_counter()
    result = subprocess.run(command, cwd=root, capture_output=True, text=True)
    seconds = time.perf_counter() - start
    lines = result.stdout.strip().splitlines()
    if result.returncode not in TIMED_STATUSES or not lines:
        raise ReplicationError(f"{shlex.join(command[1:])} failed: {result.stderr.strip() or result.stdout[-2000:]}")
    return seconds, lines[-1].strip("= ")
