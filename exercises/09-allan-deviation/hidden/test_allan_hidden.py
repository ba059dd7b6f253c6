"""Instructor tests of exercise 09."""

import numpy as np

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
