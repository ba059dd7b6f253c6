"""Public tests of exercise 03: the ADXL344's 3.9 mg/LSB, and gravity at rest."""

import numpy as np

from imukit.course.expect import close, num, shape
from imukit.course.student import student

accel_units = student("accel_units")
counts_to_ms2 = accel_units.counts_to_ms2
magnitude_g = accel_units.magnitude_g
ms2_to_mg = accel_units.ms2_to_mg


def test_one_count():
    close(
        ("1 count at 3.9 mg/LSB", "1 отсчёт при 3,9 mg/LSB"),
        counts_to_ms2(1),
        3.9e-3 * 9.80665,
        1e-9,
        "m/s²",
    )


def test_board_lying_flat_reads_about_1_g():
    # 256 counts on z: 256 × 3.9 mg = 998.4 mg.
    close(("256 counts", "256 отсчётов"), counts_to_ms2(256), 9.7910, 1e-3, "m/s²")


def test_standard_gravity_is_1000_mg():
    close(("9.80665 m/s² in mg", "9,80665 м/с² в mg"), ms2_to_mg(9.80665), 1000.0, 1e-9, "mg")


def test_magnitude_of_a_tilted_board_at_rest():
    # At rest the accelerometer measures gravity, whatever the tilt: |a| = 1 g.
    ang = np.linspace(0, np.pi, 7)
    acc = 9.80665 * np.column_stack([np.sin(ang), np.zeros(7), np.cos(ang)])
    got = magnitude_g(acc)
    shape(("magnitude_g of (7, 3)", "magnitude_g для массива (7, 3)"), got, (7,))
    close(("|a| at rest", "|a| в покое"), got, np.ones(7), 1e-9, "g")


def test_other_ranges_use_their_own_step():
    # Outside full resolution, the ADXL344 at ±16 g steps 31.2 mg per count; ±2 g: 3.9 mg.
    for step in (31.2, 7.8, 3.9):
        close(
            (f"100 counts at {step} mg/LSB", f"100 отсчётов при {num(step)} mg/LSB"),
            counts_to_ms2(100, mg_per_lsb=step),
            100 * step * 1e-3 * 9.80665,
            1e-9,
            "m/s²",
        )
