"""Wall-clock timing on a shared machine: medians of repeated calls, the best of several rounds.

The median shrugs off single slow calls; the best round shrugs off a burst of load from other processes,
which otherwise moves a result by 10-30%. Timings are printed, never written into an output file.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

import numpy as np

from replication.world.env import MultiUAVEnv


def best_of(fn: Callable[[], object], repeats: int, rounds: int = 5, warmup: int = 3) -> float:
    """Seconds per call of ``fn``: the median of ``repeats`` calls, best of ``rounds`` such rounds.

    The median shrugs off single slow calls; the best round shrugs off a burst of load from other
    processes on a shared machine, which otherwise moves the result by 10-30%.
    """
    for _ in range(warmup):
        fn()
    medians = []
    for _ in range(rounds):
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            fn()
            times.append(time.perf_counter() - start)
        medians.append(statistics.median(times))
    return min(medians)


def median_step_us(env: MultiUAVEnv, steps: int = 2000, rounds: int = 5, seed: int = 0) -> float:
    """Median wall time of one ``env.step`` in µs under uniform random actions, best of ``rounds`` rounds.

    Resets are not timed; the best round's median damps the noise of a shared machine.
    """
    rng = np.random.default_rng(seed)
    actions = rng.uniform(-1.0, 1.0, size=(steps, *env.action_space.shape)).astype(np.float32)
    medians = []
    for _ in range(rounds):
        times = np.empty(steps)
        episode = 0
        env.reset(seed=seed)
        for t in range(steps):
            start = time.perf_counter_ns()
            _, _, terminated, truncated, _ = env.step(actions[t])
            times[t] = time.perf_counter_ns() - start
            if terminated or truncated:
                episode += 1
                env.reset(seed=seed + episode)
        medians.append(float(np.median(times)) / 1000.0)
    return min(medians)
