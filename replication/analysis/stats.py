"""Statistics over seeds, in the style of rliable: small pure functions over arrays of shape (runs, ...).

Axis 0 is always the run (seed) axis; any trailing axes (episode bins, metrics) are carried along and
handled at once, with the same bootstrap resamples for every trailing position. Every bootstrap draws from
``np.random.default_rng(seed)``, so a given seed gives the same interval on every machine and every call.
Confidence intervals are percentile bootstrap intervals over runs; two groups are resampled independently
of each other (a stratified bootstrap), so they may hold different numbers of runs.
"""

from __future__ import annotations

import numpy as np

LEVEL = 0.95


def _runs(x) -> np.ndarray:
    x = np.asarray(x, dtype=float)
    if x.ndim == 0 or x.shape[0] == 0:
        raise ValueError(f"expected an array of shape (runs, ...) with at least one run, got shape {x.shape}")
    return x


def _percentiles(samples: np.ndarray, level: float) -> tuple[np.ndarray, np.ndarray]:
    tail = 100.0 * (1.0 - level) / 2.0
    low, high = np.percentile(samples, [tail, 100.0 - tail], axis=0)
    return low, high


def bootstrap_indices(rng: np.random.Generator, runs: int, samples: int) -> np.ndarray:
    """``samples`` resamples (with replacement) of ``range(runs)``: an int array of shape (samples, runs)."""
    if samples < 1:
        raise ValueError(f"bootstrap samples must be >= 1, got {samples}")
    return rng.integers(0, runs, size=(samples, runs))


def mean_ci(x, samples: int, seed: int, level: float = LEVEL) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mean over runs and its percentile-bootstrap CI: three arrays of shape ``x.shape[1:]``."""
    x = _runs(x)
    idx = bootstrap_indices(np.random.default_rng(seed), x.shape[0], samples)
    boot = x[idx].mean(axis=1)  # (samples, ...)
    low, high = _percentiles(boot, level)
    return x.mean(axis=0), low, high


def iqm(x, axis: int = 0) -> np.ndarray:
    """Interquartile mean: the mean of the middle 50% of values along ``axis`` (25% trimmed from each end).

    As rliable (``scipy.stats.trim_mean(x, 0.25)``, to the bit: the same partition and mean, NaN where a slice
    holds one): ``int(0.25 * n)`` values are cut from each end, so with fewer than 4 values it is the plain mean.
    Written out because importing scipy.stats costs every process that tabulates 1.5 CPU seconds.
    """
    x = np.moveaxis(np.asarray(x, dtype=float), axis, -1)
    n = x.shape[-1]
    if n == 0:
        return np.full(x.shape[:-1], np.nan)
    cut = int(0.25 * n)
    middle = np.partition(x, (cut, n - cut - 1), axis=-1)[..., cut : n - cut]
    return np.where(np.isnan(x).any(axis=-1), np.nan, middle.mean(axis=-1))


def iqm_ci(x, samples: int, seed: int, level: float = LEVEL) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """IQM over runs and its percentile-bootstrap CI."""
    x = _runs(x)
    idx = bootstrap_indices(np.random.default_rng(seed), x.shape[0], samples)
    boot = iqm(x[idx], axis=1)
    low, high = _percentiles(boot, level)
    return iqm(x, axis=0), low, high


def probability_of_improvement(x, y) -> np.ndarray:
    """P(X > Y) for one run X of group ``x`` and one run Y of group ``y``, ties counting one half.

    The Mann-Whitney U statistic divided by ``n_x * n_y``: 1.0 when every run of ``x`` beats every run of
    ``y``, 0.5 when they are indistinguishable, 0.0 when every run of ``y`` wins.
    """
    x, y = _runs(x), _runs(y)
    a = x[:, None, ...]
    b = y[None, :, ...]
    return ((a > b) + 0.5 * (a == b)).mean(axis=(0, 1))


def _two_group_bootstrap(x, y, statistic, samples: int, seed: int, level: float):
    x, y = _runs(x), _runs(y)
    rng = np.random.default_rng(seed)
    ix = bootstrap_indices(rng, x.shape[0], samples)
    iy = bootstrap_indices(rng, y.shape[0], samples)
    boot = np.stack([statistic(x[i], y[j]) for i, j in zip(ix, iy, strict=True)])
    low, high = _percentiles(boot, level)
    return statistic(x, y), low, high


def probability_of_improvement_ci(
    x, y, samples: int, seed: int, level: float = LEVEL
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """P(X > Y) and its CI, resampling the runs of each group independently."""
    return _two_group_bootstrap(x, y, probability_of_improvement, samples, seed, level)


def _mean_difference(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    return x.mean(axis=0) - y.mean(axis=0)


def mean_difference_ci(
    x, y, samples: int, seed: int, level: float = LEVEL
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """mean(x) - mean(y) over runs and its CI, resampling the runs of each group independently."""
    return _two_group_bootstrap(x, y, _mean_difference, samples, seed, level)


def bin_episodes(values, bin_episodes: int) -> tuple[np.ndarray, np.ndarray]:
    """Average consecutive episodes in bins of ``bin_episodes``: ``values`` (runs, episodes) -> (ends, binned).

    ``ends`` holds the last (1-based) episode of each bin; ``binned`` has shape (runs, n_bins). When the
    episode count is not a multiple of the bin size the last bin is shorter and averages what is left.
    """
    values = np.asarray(values, dtype=float)
    if values.ndim != 2:
        raise ValueError(f"expected values of shape (runs, episodes), got shape {values.shape}")
    if bin_episodes < 1:
        raise ValueError(f"bin_episodes must be >= 1, got {bin_episodes}")
    episodes = values.shape[1]
    if episodes == 0:
        raise ValueError("expected at least one episode to bin")
    starts = np.arange(0, episodes, bin_episodes)
    ends = np.minimum(starts + bin_episodes, episodes)
    binned = np.stack([values[:, s:e].mean(axis=1) for s, e in zip(starts, ends, strict=True)], axis=1)
    return ends, binned


def slope(values, episodes) -> np.ndarray:
    """Least-squares slope of each run's ``values`` (runs, n) against ``episodes`` (n,): shape (runs,)."""
    values = np.asarray(values, dtype=float)
    t = np.asarray(episodes, dtype=float)
    if values.ndim != 2 or values.shape[1] != t.shape[0] or t.shape[0] < 2:
        raise ValueError(f"expected values (runs, n) with n >= 2 matching episodes ({t.shape[0]}), got {values.shape}")
    tc = t - t.mean()
    return (values - values.mean(axis=1, keepdims=True)) @ tc / (tc @ tc)
