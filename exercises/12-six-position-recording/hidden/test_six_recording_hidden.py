"""Instructor tests of exercise 12: another seed and heading, and a missing face is refused."""

import numpy as np
import pytest

from imukit.course.expect import close, shape
from imukit.course.student import student
from imukit.sensors.presets import imu
from imukit.sim import simulate, six_position

calibrate_recording = student("six_recording").calibrate_recording
# A part drawn at random within its datasheet errors, not the typical part of the public
# tests: a C worked out from imukit's model of the course board, not fitted to the recording,
# fails here.
PART = 1207


def test_holds_during_a_tumble():
    rec, truth = simulate(
        six_position(dwell=3.0, transition=1.5, heading_deg=-70.0),
        imu("course", part_seed=PART),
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
    full, _ = simulate(
        six_position(dwell=3.0, transition=1.5), imu("course", part_seed=PART), rate_hz=100.0, rng=1
    )
    shape(
        ("C from all six faces", "C по всем шести положениям"),
        calibrate_recording(full.acc, 100.0),
        (4, 3),
    )
    rec, truth = simulate(
        six_position(dwell=3.0, transition=1.5, faces=["+z", "-z", "+x", "-x", "+y"]),
        imu("course", part_seed=PART),
        rate_hz=100.0,
        rng=1,
    )
    with pytest.raises(ValueError):
        calibrate_recording(rec.acc, 100.0)


def test_other_gravity_is_used():
    rec, truth = simulate(
        six_position(dwell=3.0, transition=1.5), imu("course", part_seed=PART), rate_hz=100.0, rng=7
    )
    c_std = calibrate_recording(rec.acc, 100.0)
    c_moon = calibrate_recording(rec.acc, 100.0, g=1.62)
    shape(("C for the standard g", "C для стандартного g"), c_std, (4, 3))
    still = np.linalg.norm(truth.omega, axis=1) < 1e-9
    cal = np.column_stack([rec.acc, np.ones(len(rec.acc))])[still] @ c_std
    close(
        (
            "median |calibrated| at rest, g = 9.80665",
            "медиана |калиброванного| в покое, g = 9,80665",
        ),
        np.median(np.linalg.norm(cal, axis=1)),
        9.80665,
        0.03,
        "m/s²",
    )
    close(("C scales with g", "C пропорциональна g"), c_moon, c_std * 1.62 / 9.80665, 1e-9)
