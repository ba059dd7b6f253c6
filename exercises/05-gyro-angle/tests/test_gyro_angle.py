"""Public tests of exercise 05: a turntable at known rates."""

import numpy as np

from imukit.course.expect import close, num, shape
from imukit.course.student import student

gyro_angle = student("gyro_angle")
counts_to_rads = gyro_angle.counts_to_rads
integrate_angle = gyro_angle.integrate_angle


def test_full_scale():
    # 28000 counts × 8.75 mdps = 245 °/s, the top of the range.
    close(
        ("28000 counts", "28000 отсчётов"), counts_to_rads(28000), np.radians(245.0), 1e-9, "rad/s"
    )


def test_constant_rate_quarter_turn():
    dt = 0.01
    rate = np.full(101, np.radians(90.0))  # 90 °/s for 1 s
    ang = integrate_angle(rate, dt)
    shape(("integrate_angle of 101 samples", "integrate_angle для 101 отсчёта"), ang, (101,))
    close(("angle at t = 0", "угол при t = 0"), ang[0], 0.0, 1e-12, "rad")
    close(
        ("angle after 1 s at 90 °/s", "угол через 1 с при 90 °/с"), ang[-1], np.pi / 2, 1e-9, "rad"
    )


def test_oscillating_table():
    # rate = A·cos(2πft) -> angle = A / (2πf) · sin(2πft)
    dt, f, a = 0.005, 0.5, 2.0
    t = np.arange(0, 4, dt)
    ang = integrate_angle(a * np.cos(2 * np.pi * f * t), dt)
    close(
        ("angle of an oscillating table", "угол качающегося стола"),
        ang,
        a / (2 * np.pi * f) * np.sin(2 * np.pi * f * t),
        1e-3,
        "rad",
    )


def test_other_ranges_use_their_own_step():
    # the I3G4250D's other ranges: ±500 °/s reads 17.5 mdps per count, ±2000 °/s 70 mdps
    for step in (17.5, 70.0):
        close(
            (f"1000 counts at {step} mdps/LSB", f"1000 отсчётов при {num(step)} mdps/LSB"),
            counts_to_rads(1000, mdps_per_lsb=step),
            np.radians(step),
            1e-12,
            "rad/s",
        )
