"""Instructor tests of exercise 12: another seed and heading, and a missing face is refused."""

import numpy as np
import pytest

from imukit.course.expect import close
from imukit.course.student import student
from imukit.sensors.presets import imu
from imukit.sim import simulate, six_position

calibrate_recording = student("six_recording").calibrate_recording


def test_holds_during_a_tumble():
    rec, truth = simulate(
        six_position(dwell=3.0, transition=1.5, heading_deg=-70.0),
        imu("course"),
        rate_hz=100.0,
        rng=99,
    )
    g = float(np.linalg.norm(truth.specific_force[0]))
    c = calibrate_recording(rec.acc, 100.0, g=g)
    cal = np.column_stack([rec.acc, np.ones(len(rec.acc))]) @ c
    still = np.linalg.norm(truth.omega, axis=1) < 1e-9
    err = cal[still] - truth.specific_force[still]
    close(
        ("mean calibrated error at rest", "средняя ошибка после калибровки в покое"),
        np.abs(err.mean(axis=0)),
        [0, 0, 0],
        0.03,
        "m/s²",
    )


def test_missing_face_is_refused():
    rec, truth = simulate(
        six_position(dwell=3.0, transition=1.5, faces=["+z", "-z", "+x", "-x", "+y"]),
        imu("course"),
        rate_hz=100.0,
        rng=1,
    )
    with pytest.raises(ValueError):
        calibrate_recording(rec.acc, 100.0)


def test_other_gravity_is_used():
    rec, truth = simulate(
        six_position(dwell=3.0, transition=1.5), imu("course"), rate_hz=100.0, rng=7
    )
    c_std = calibrate_recording(rec.acc, 100.0)
    c_moon = calibrate_recording(rec.acc, 100.0, g=1.62)
    close(("C scales with g", "C пропорциональна g"), c_moon, c_std * 1.62 / 9.80665, 1e-9)
