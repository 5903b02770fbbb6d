"""One pending re-evaluation timer in snakemake's scheduler, not one more per finished job (docs/dag.md).

Snakemake 9.27.1 ends every pass of its scheduling loop by starting a timer (``--max-jobs-per-timespan``'s
timespan, 1 s by default) whose release runs the next pass. A finished job also releases the loop, and that pass
starts one more timer, so after N finished jobs N timers fire every second, each running a whole pass over the
DAG: in a study of hundreds of jobs the scheduler takes a quarter of a core from the training jobs beside it.
The loop needs a pass within that timespan of every pass, and one pending timer gives it that.
"""

from __future__ import annotations

import threading
import time

PATCHED_VERSION = "9.27.1"


def schedule_reevaluation_once(scheduler, delay: float) -> None:
    """Start a timer that wakes ``scheduler``'s loop in ``delay`` s, unless one pending already wakes it sooner."""
    deadline = time.monotonic() + delay
    pending = getattr(scheduler, "_reevaluation_deadline", None)
    if pending is not None and pending <= deadline:
        return
    scheduler._reevaluation_deadline = deadline

    def wake() -> None:
        if scheduler._reevaluation_deadline == deadline:
            scheduler._reevaluation_deadline = None
        scheduler._open_jobs.release()

    threading.Timer(delay, wake).start()


def keep_one_timer(snakemake_version: str) -> bool:
    """Install ``schedule_reevaluation_once`` in snakemake's scheduler; only on the version whose loop it was read from.

    Returns whether it was installed. Another version keeps its own scheduler untouched.
    """
    if snakemake_version != PATCHED_VERSION:
        return False
    from snakemake.scheduling.job_scheduler import JobScheduler

    # snakemake's own spelling of the method it calls at the end of each pass
    JobScheduler._schedule_reevalutation = schedule_reevaluation_once
    return True
