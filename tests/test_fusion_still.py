"""Gyro offsets learned at rest whatever their size (issue 13, part 2).

The course board (``imukit simulate static``) has gyro offsets of 15–25 °/s and
accelerometer offsets of 0.3–0.5 m/s². Lying still, every fusion filter must find the
gyro offset from the spread of gyro, acc and field (not their magnitude) and stay level:
within 1° of the level its accelerometer measures (the accelerometer's own offsets tilt
that by about 2° from the true level; only an accelerometer calibration removes those,
lesson 8). ``rest_bias=False, motion_bias=False`` (``--no-bias``) shows what goes wrong.
"""

from __future__ import annotations

import numpy as np
import pytest

from imukit import rotations
from imukit.fusion import run

FILTERS = ("madgwick", "mahony", "complementary", "vqf")


def _still(seconds: float, seed: int):
    from imukit.sensors.presets import imu
    from imukit.sim import simulate
    from imukit.sim.motions import get

    rec, _ = simulate(get("static"), imu("course"), rate_hz=100.0, duration=seconds, rng=seed)
    return rec


def _tilt_from_acc_level(rec, o) -> np.ndarray:
    """Angle (°) between the estimate's up and the accelerometer's mean direction."""
    a = rec.acc.mean(axis=0)
    a /= np.linalg.norm(a)
    up = rotations.rotate_inverse(o.q, np.array([0.0, 0.0, 1.0]))
    return np.degrees(np.arccos(np.clip(up @ a, -1.0, 1.0)))


def _check(seconds, seed, compare_without=True):
    rec = _still(seconds, seed)
    t = rec.t - rec.t[0]
    after = t >= 10.0
    offset = np.degrees(np.median(rec.gyr, axis=0))
    assert np.abs(offset).min() > 10.0  # the board really is uncalibrated
    for name in FILTERS:
        o = run(rec, name)
        tilt = _tilt_from_acc_level(rec, o)[after].max()
        assert tilt < 1.0, (name, seed, float(tilt))
        assert np.abs(np.degrees(o.bias) - offset).max() < 0.2, (name, np.degrees(o.bias))
        # Without the estimate the bias check above fails, and the tilt is worse: off level by
        # the offset over the gain at rest (beyond 1° for all but the complementary filter,
        # whose 32 s⁻¹ at rest holds a 25 °/s offset to ~0.8°; in motion, at 3.2 s⁻¹, it is 8°).
        if not compare_without:
            continue
        bad = run(rec, name, rest_bias=False, motion_bias=False)
        worse = _tilt_from_acc_level(rec, bad)[after].max()
        assert worse > 0.5 and worse > 2.0 * tilt, (name, float(worse), float(tilt))


def test_uncalibrated_still_board_stays_level_for_a_minute():
    _check(60.0, 4242)


# the seed is the acceptance test; one more seed is a sweep (`pytest -m sweep`; seeds 1
# and 99 pass too: run them by hand when the filters change)
@pytest.mark.slow
@pytest.mark.parametrize("seed", [4242, pytest.param(7, marks=pytest.mark.sweep)])
def test_uncalibrated_still_board_stays_level_for_ten_minutes(seed):
    # the run without the estimate, which shows the test can fail, is the minute's above
    _check(600.0, seed, compare_without=False)


def test_a_steady_turn_with_a_field_is_not_rest():
    # a turntable at 30 °/s: gyro and acc are steady, the field is not, so no bias is learned
    from imukit.sensors.presets import imu
    from imukit.sim import simulate
    from imukit.sim.motions import turntable

    rec, truth = simulate(
        turntable(rate_dps=30.0, rest=2.0), imu("course").only("noise"), rate_hz=100.0, rng=3
    )
    for name in FILTERS:
        o = run(rec, name)
        assert np.abs(np.degrees(o.bias)).max() < 0.5, (name, np.degrees(o.bias))
