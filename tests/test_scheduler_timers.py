"""The scheduler patch keeps one re-evaluation timer pending however many passes ask, and the loop still wakes."""

import threading

import snakemake
from snakemake.scheduling.job_scheduler import JobScheduler

from replication.scheduler_timers import PATCHED_VERSION, keep_one_timer, schedule_reevaluation_once


class LoopStub:
    """What of snakemake's JobScheduler the timer touches: the semaphore its loop waits on."""

    def __init__(self):
        self._open_jobs = threading.Semaphore(0)


def timer_threads():
    return [t for t in threading.enumerate() if isinstance(t, threading.Timer) and t.is_alive()]


def test_many_passes_leave_one_timer_and_it_wakes_the_loop():
    loop = LoopStub()
    before = len(timer_threads())
    for _ in range(200):  # 200 passes, as after 200 finished jobs
        schedule_reevaluation_once(loop, 0.2)
    assert len(timer_threads()) - before == 1
    assert loop._open_jobs.acquire(timeout=5)
    assert not loop._open_jobs.acquire(timeout=0.5), "one timer, one wake-up"
    schedule_reevaluation_once(loop, 0.05)  # the pass that wake-up runs arms the next timer
    assert loop._open_jobs.acquire(timeout=5)


def test_a_sooner_request_is_not_held_back_by_a_later_timer():
    loop = LoopStub()
    schedule_reevaluation_once(loop, 30)
    schedule_reevaluation_once(loop, 0.05)
    assert loop._open_jobs.acquire(timeout=5)
    for t in timer_threads():
        t.cancel()


def test_installed_on_the_pinned_snakemake_only():
    assert snakemake.__version__ == PATCHED_VERSION  # constraints.txt pins it; a new pin re-reads the loop
    assert keep_one_timer(PATCHED_VERSION)
    assert JobScheduler._schedule_reevalutation is schedule_reevaluation_once
    assert keep_one_timer("9.28.0") is False
