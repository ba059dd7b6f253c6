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


def test_magnitude_of_each_row():
    acc = np.array([[3.0, 4.0, 0.0], [0.0, 0.0, -9.80665], [1.0, 2.0, 2.0]])
    close(
        ("|a| of each of 3 rows", "|a| каждой из 3 строк"),
        accel_units.magnitude_g(acc),
        np.array([5.0, 9.80665, 3.0]) / 9.80665,
        1e-9,
        "g",
    )


def test_other_step_in_mg():
    close(
        ("−50 counts at 7.8 mg/LSB", "−50 отсчётов при 7,8 mg/LSB"),
        ms2_to_mg(counts_to_ms2(-50, 7.8)),
        -390.0,
        1e-9,
        "mg",
    )
