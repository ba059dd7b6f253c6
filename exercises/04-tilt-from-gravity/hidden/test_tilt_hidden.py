"""Instructor tests of exercise 04: the board upside down, units do not matter."""

import numpy as np

from imukit.course.expect import close
from imukit.course.student import student

roll_pitch = student("tilt").roll_pitch


def test_upside_down_is_roll_pi():
    close(
        ("|roll| upside down", "|крен| платы вверх дном"),
        abs(roll_pitch([0.0, 0.0, -9.8])[0]),
        np.pi,
        1e-9,
        "rad",
    )


def test_units_do_not_matter():
    a = np.array([0.3, -0.5, 0.8])
    close(
        ("same angles in g and in m/s²", "одинаковые углы в g и в м/с²"),
        roll_pitch(a),
        roll_pitch(a * 9.80665),
        1e-12,
        "rad",
    )
