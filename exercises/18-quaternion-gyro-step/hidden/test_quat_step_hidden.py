"""Instructor tests of exercise 18: against imukit's own integration (one convention), and unit norm."""

import numpy as np

from imukit import rotations
from imukit.course.expect import close, shape
from imukit.course.student import student

gyro_step = student("quat_step").gyro_step


def test_same_as_the_library_for_a_tumble():
    rng = np.random.default_rng(18)
    gyr = rng.normal(0, 1.0, (300, 3))
    q = np.array([1.0, 0, 0, 0])
    for w in gyr:
        q = gyro_step(q, w, 0.01)
    ref = rotations.integrate_rate(np.array([1.0, 0, 0, 0]), gyr, 0.01)[-1]
    close(
        (
            "attitude error against imukit.rotations",
            "ошибка ориентации относительно imukit.rotations",
        ),
        np.degrees(rotations.angle_between(q, ref)),
        0.0,
        1e-6,
        "°",
    )
    close("|q|", np.linalg.norm(q), 1.0, 1e-12)


def test_norm_is_restored():
    q = np.array([2.0, 0.0, 0.0, 0.0])
    q1 = gyro_step(q, [1.0, 2.0, 3.0], 0.001)
    shape(("q after a step", "q после шага"), q1, (4,))
    close("|q|", np.linalg.norm(q1), 1.0, 1e-12)
