"""``replication.analysis.stats``: bootstrap CIs, IQM, probability of improvement and binning on known arrays."""

import numpy as np
import pytest

from replication.analysis import stats


def test_bootstrap_ci_covers_the_mean_and_is_deterministic_under_a_seed():
    x = np.random.default_rng(0).normal(3.0, 1.0, size=(10, 4))
    mean, low, high = stats.mean_ci(x, samples=500, seed=7)
    assert mean.shape == low.shape == high.shape == (4,)
    np.testing.assert_allclose(mean, x.mean(axis=0))
    assert np.all(low <= mean) and np.all(mean <= high) and np.all(low < high)
    again = stats.mean_ci(x, samples=500, seed=7)
    for a, b in zip((mean, low, high), again, strict=True):
        assert np.array_equal(a, b)
    other = stats.mean_ci(x, samples=500, seed=8)
    assert not np.array_equal(low, other[1])


def test_bootstrap_ci_of_a_constant_is_a_point_and_of_one_run_is_its_value():
    mean, low, high = stats.mean_ci(np.full((5,), 2.5), samples=100, seed=0)
    assert mean == low == high == 2.5
    mean, low, high = stats.mean_ci(np.array([[1.0, 2.0]]), samples=100, seed=0)
    assert np.array_equal(low, [1.0, 2.0]) and np.array_equal(high, [1.0, 2.0])


def test_bootstrap_ci_has_roughly_nominal_coverage():
    rng = np.random.default_rng(1)
    hits = 0
    for k in range(200):
        x = rng.normal(0.0, 1.0, size=30)
        _, low, high = stats.mean_ci(x, samples=300, seed=k)
        hits += low <= 0.0 <= high
    assert 0.85 <= hits / 200 <= 0.99


def test_iqm_on_known_arrays():
    assert stats.iqm(np.arange(1.0, 9.0)) == pytest.approx(4.5)  # trims 1,2 and 7,8: mean of 3..6
    assert stats.iqm(np.array([0.0, 1.0, 2.0, 3.0, 100.0])) == pytest.approx(2.0)  # trims 0 and 100
    assert stats.iqm(np.array([1.0, 2.0, 9.0])) == pytest.approx(4.0)  # fewer than 4: plain mean
    np.testing.assert_allclose(stats.iqm(np.array([[1.0, 10.0], [2.0, 20.0], [3.0, 30.0], [4.0, 40.0]])), [2.5, 25])
    value, low, high = stats.iqm_ci(np.arange(8.0), samples=200, seed=0)
    assert low <= value <= high


def test_iqm_is_scipy_s_trim_mean_to_the_bit():
    """The interquartile mean is written out (no scipy.stats import in the tabulating processes): it must give
    scipy.stats.trim_mean(x, 0.25)'s bits, NaN where a slice holds one, on any shape and axis, ties included."""
    from scipy.stats import trim_mean

    rng = np.random.default_rng(0)
    for trial in range(400):
        shape = tuple(int(n) for n in rng.integers(1, 10, size=1 + trial % 3))
        x = rng.normal(size=shape) * 10.0 ** rng.integers(-3, 4)
        if trial % 4 == 1:
            x = np.round(x, 1)
        elif trial % 4 == 2:
            x = rng.integers(0, 3, size=shape).astype(float)
        elif trial % 4 == 3:
            x.flat[rng.integers(0, x.size)] = np.nan
        for axis in range(x.ndim):
            expected = np.asarray(trim_mean(x, 0.25, axis=axis))
            got = stats.iqm(x, axis=axis)
            assert got.shape == expected.shape and got.tobytes() == expected.tobytes(), (shape, axis, x)


def test_probability_of_improvement_on_known_arrays():
    high, low = np.array([5.0, 6.0, 7.0]), np.array([1.0, 2.0])
    assert stats.probability_of_improvement(high, low) == 1.0
    assert stats.probability_of_improvement(low, high) == 0.0
    assert stats.probability_of_improvement(high, high) == 0.5  # ties count half
    assert stats.probability_of_improvement(np.array([1.0, 3.0]), np.array([2.0, 2.0])) == 0.5
    assert stats.probability_of_improvement(np.array([2.0]), np.array([1.0, 2.0, 3.0])) == 0.5


def test_probability_of_improvement_ci_and_difference_ci():
    a, b = np.array([5.0, 6.0, 7.0, 8.0]), np.array([1.0, 2.0, 3.0])
    p, p_low, p_high = stats.probability_of_improvement_ci(a, b, samples=300, seed=3)
    assert p == p_low == p_high == 1.0  # every resample keeps a above b
    d, d_low, d_high = stats.mean_difference_ci(a, b, samples=300, seed=3)
    assert d == pytest.approx(6.5 - 2.0)
    assert 0 < d_low <= d <= d_high
    assert stats.mean_difference_ci(a, b, samples=300, seed=3)[1] == d_low  # seeded: same interval again
    d, d_low, d_high = stats.mean_difference_ci(b, a, samples=300, seed=3)
    assert d_low <= d <= d_high < 0


def test_binning_averages_consecutive_episodes_and_keeps_a_short_last_bin():
    values = np.arange(1.0, 11.0)[None, :].repeat(2, axis=0)  # 2 runs x 10 episodes
    values[1] *= 10
    ends, binned = stats.bin_episodes(values, 4)
    assert ends.tolist() == [4, 8, 10]
    np.testing.assert_allclose(binned, [[2.5, 6.5, 9.5], [25, 65, 95]])
    ends, binned = stats.bin_episodes(values, 5)
    assert ends.tolist() == [5, 10] and binned.shape == (2, 2)
    with pytest.raises(ValueError):
        stats.bin_episodes(values[0], 4)


def test_slope_of_a_line():
    episodes = np.arange(5, 13)
    values = np.stack([2.0 * episodes + 1.0, -0.5 * episodes])
    np.testing.assert_allclose(stats.slope(values, episodes), [2.0, -0.5])
