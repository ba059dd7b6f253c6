"""Instructor tests of exercise 14."""

import numpy as np

from imukit.course.expect import close
from imukit.course.student import student

thermal = student("thermal")
compensate = thermal.compensate
fit_offset_model = thermal.fit_offset_model


def test_exact_line():
    t = np.linspace(-20, 70, 50)
    b0, k = fit_offset_model(t, 0.01 - 0.002 * (t - 25.0))
    close(("offset", "смещение"), b0, 0.01, 1e-12)
    close(("slope", "наклон"), k, -0.002, 1e-12)


def test_compensate_other_reference():
    close(
        ("compensated", "после компенсации"),
        compensate([3.0, 5.0], [20.0, 40.0], 1.0, 0.1, t_ref=20.0),
        [2.0, 2.0],
        1e-12,
    )


def test_fit_other_reference():
    t = np.linspace(-5, 45, 11)
    b0, k = fit_offset_model(t, 0.5 + 0.01 * (t - 10.0), t_ref=10.0)
    close(("offset at 10 °C", "смещение при 10 °C"), b0, 0.5, 1e-12)
    close(("slope", "наклон"), k, 0.01, 1e-12)
