"""Instructor tests of exercise 03."""

import numpy as np

from imukit.course.expect import close
from imukit.course.student import student

accel_units = student("accel_units")
counts_to_ms2 = accel_units.counts_to_ms2
ms2_to_mg = accel_units.ms2_to_mg


def test_other_sensitivity_and_arrays():
    # MPU-6050 at ±2 g: 16384 LSB/g, i.e. 1000/16384 mg/LSB.
    got = counts_to_ms2(np.array([16384, -16384, 0]), mg_per_lsb=1000 / 16384)
    close(("MPU-6050 counts", "отсчёты MPU-6050"), got, [9.80665, -9.80665, 0.0], 1e-9, "m/s²")


def test_round_trip():
    c = np.arange(-512, 512, 7)
    close(
        ("counts -> m/s² -> mg", "отсчёты -> м/с² -> mg"),
        ms2_to_mg(counts_to_ms2(c)),
        c * 3.9,
        1e-9,
        "mg",
    )
