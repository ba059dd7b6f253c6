"""Instructor tests of exercise 09."""

import numpy as np
import pytest

from imukit.course.expect import close
from imukit.course.student import student

allan_deviation = student("allan").allan_deviation


def test_alternating_signal():
    # 0, 1, 0, 1, …: at m = 1 every difference is ±1, σ² = 1/2.
    x = np.tile([0.0, 1.0], 500)
    _, adev = allan_deviation(x, 1.0, [1, 2])
    close(
        ("Allan deviation of 0, 1, 0, 1, …", "девиация Аллана ряда 0, 1, 0, 1, …"),
        adev,
        [np.sqrt(0.5), 0.0],
        1e-12,
    )


def test_leftover_samples_are_dropped():
    x = np.concatenate([np.tile([0.0, 1.0], 50), [100.0]])  # 101 samples; the last is alone
    _, adev = allan_deviation(x, 1.0, [2])
    close(
        (
            "Allan deviation ignoring an incomplete cluster",
            "девиация Аллана без неполного кластера",
        ),
        adev,
        [0.0],
        1e-12,
    )


def test_two_clusters_and_other_rate():
    x = np.concatenate([np.full(30, 2.0), np.full(30, -1.0)])
    taus, adev = allan_deviation(x, 4.0, [30])
    close(("τ at 4 Hz, m = 30", "τ при 4 Гц и m = 30"), taus, [7.5], 1e-12, "s")
    close(("σ of two clusters", "σ двух кластеров"), adev, [3 / np.sqrt(2)], 1e-12)


def test_one_cluster_is_refused():
    _, adev = allan_deviation(np.ones(10), 1.0, [5])  # two clusters: answered
    close(
        ("σ of a constant at m = 5 of 10", "σ постоянного сигнала при m = 5 из 10"),
        adev,
        [0.0],
        1e-12,
    )
    with pytest.raises(ValueError):
        allan_deviation(np.ones(10), 1.0, [6])
