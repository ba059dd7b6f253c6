"""Strapdown drift against its analytic growth (zero-velocity updates: test_zupt.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from imukit.analysis.drift import (
    attitude,
    cumtrapz,
    gyro_bias_drift,
    level_attitude,
    offset_drift,
    offset_for_drift,
    strapdown,
    tilt_drift,
    white_noise_drift,
)
from imukit.errors import AnalysisError
from imukit.rotations import from_axis_angle, rotate, rotate_inverse
from imukit.units import G0, to_si

RATE = 100.0


def still(n, offset=(0.0, 0.0, 0.0)):
    """Specific force of a level sensor at rest, plus an offset (m/s²)."""
    return np.tile([0.0, 0.0, G0], (n, 1)) + np.asarray(offset)


def test_at_rest_without_errors_nothing_moves():
    nav = strapdown(still(1000), np.zeros((1000, 3)), rate_hz=RATE)
    assert np.abs(nav.pos).max() < 1e-12 and np.abs(nav.vel).max() < 1e-12


def test_offset_drifts_half_b_t_squared_exactly():
    b = to_si(80, "mg")
    n = 6001  # 60 s
    nav = strapdown(still(n, (b, 0, 0)), np.zeros((n, 3)), rate_hz=RATE)
    v, p = offset_drift(b, nav.t)
    np.testing.assert_allclose(nav.vel[:, 0], v, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(nav.pos[:, 0], p, rtol=1e-10, atol=1e-12)
    assert nav.pos[-1, 0] == pytest.approx(1412.2, abs=0.1)  # 80 mg for a minute: 1.4 km


def test_the_lecture_claim_100_km_in_an_hour():
    b = offset_for_drift(100e3, 3600.0)
    assert b == pytest.approx(0.015432, abs=1e-6)  # m/s²
    assert b / (G0 * 1e-3) == pytest.approx(1.574, abs=1e-3)  # mg: a good MEMS part, not a bad one
    _, p80 = offset_drift(to_si(80, "mg"), 3600.0)
    assert p80 / 1e3 == pytest.approx(5083.77, abs=0.01)  # 80 mg for an hour: about 5100 km


def test_white_noise_growth_over_many_seeds():
    n_runs, n, density = 400, 3001, 2e-3  # m/s²/√Hz, 30 s at 100 Hz
    rng = np.random.default_rng(0)
    noise = density * math.sqrt(RATE) * rng.normal(size=(n_runs, n))
    vel = np.stack([cumtrapz(r, 1 / RATE) for r in noise])
    pos = np.stack([cumtrapz(v, 1 / RATE) for v in vel])
    t = np.arange(n) / RATE
    sv, sp = white_noise_drift(density, t, rate_hz=RATE)
    tol = 4 / math.sqrt(2 * n_runs)  # relative σ of a standard deviation from n_runs draws, ×4
    for k in (100, 1000, 3000):
        assert np.std(vel[:, k]) == pytest.approx(sv[k], rel=tol)
        assert np.std(pos[:, k]) == pytest.approx(sp[k], rel=tol)
    # the continuous formula σ·√(t³/3) is the limit of the discrete one
    cv, cp = white_noise_drift(density, t[-1])
    assert sp[-1] == pytest.approx(cp, rel=1e-3) and sv[-1] == pytest.approx(cv, rel=1e-3)


def test_white_noise_through_strapdown_over_seeds():
    n_runs, n, density = 60, 2001, 5e-3
    ends = []
    for seed in range(n_runs):
        rng = np.random.default_rng(100 + seed)
        f = still(n) + density * math.sqrt(RATE) * rng.normal(size=(n, 3))
        ends.append(strapdown(f, np.zeros((n, 3)), rate_hz=RATE).pos[-1])
    ends = np.array(ends)
    _, sp = white_noise_drift(density, (n - 1) / RATE, rate_hz=RATE)
    # 3 axes × 60 runs = 180 draws
    assert np.sqrt(np.mean(ends**2)) == pytest.approx(sp, rel=4 / math.sqrt(2 * 180))


def test_tilt_error_leaks_gravity():
    theta = math.radians(1.0)
    q_true = from_axis_angle(np.array([0.0, 1.0, 0.0]), np.array(theta))  # pitched, at rest
    n = 1001
    f = np.tile(rotate_inverse(q_true, np.array([0.0, 0.0, G0])), (n, 1))
    nav = strapdown(f, np.zeros((n, 3)), rate_hz=RATE)  # integrated as if level
    v, p = tilt_drift(theta, nav.t)
    np.testing.assert_allclose(np.hypot(nav.pos[:, 0], nav.pos[:, 1]), p, rtol=1e-9, atol=1e-12)
    assert p[-1] == pytest.approx(0.5 * G0 * math.sin(theta) * 100, rel=1e-12)  # 8.6 m in 10 s


def test_gyro_bias_tilts_and_drifts_as_the_formula():
    b = math.radians(0.5)  # 0.5 °/s about x
    n = 2001
    nav = strapdown(still(n), np.tile([b, 0.0, 0.0], (n, 1)), rate_hz=RATE)
    theta, v, p = gyro_bias_drift(b, nav.t)
    # the sensor believes it tilts about x, so gravity leaks along ∓y
    np.testing.assert_allclose(np.abs(nav.vel[:, 1]), v, rtol=2e-3, atol=1e-6)
    np.testing.assert_allclose(np.abs(nav.pos[:, 1]), p, rtol=2e-3, atol=1e-6)
    assert p[-1] == pytest.approx(G0 * b * 20**3 / 6, rel=2e-3)  # small-angle limit g·b·t³/6


def test_attitude_of_a_constant_turn():
    w = np.tile([0.0, 0.0, math.pi / 2], (101, 1))  # 90 °/s about up for 1 s
    q = attitude(w, 0.01)
    np.testing.assert_allclose(rotate(q[-1], np.array([1.0, 0.0, 0.0])), [0, 1, 0], atol=1e-12)


def test_level_attitude_points_the_measured_gravity_up():
    q_true = from_axis_angle(np.array([1.0, 2.0, 0.0]), np.array(0.3))
    f = rotate_inverse(q_true, np.array([0.0, 0.0, G0]))
    np.testing.assert_allclose(rotate(level_attitude(f), f), [0, 0, G0], atol=1e-12)


def test_bad_input():
    with pytest.raises(AnalysisError, match=r"\(N, 3\)"):
        strapdown(np.zeros(10), None, rate_hz=RATE)
    with pytest.raises(AnalysisError, match="sample rate"):
        strapdown(still(10), None)


def test_simulated_offset_drifts_as_the_formula():
    sim = pytest.importorskip("imukit.sim")
    from imukit.sensors.models import IMUModel
    from imukit.sensors.presets import imu
    from imukit.sim.motions import static

    acc = imu("course").acc.only("offset")
    board = IMUModel(name="offset only", acc=acc, gyr=imu("course").gyr.ideal())
    rec, truth = sim.simulate(static(duration=20.0, heading_deg=30.0), board, rate_hz=RATE, rng=0)
    g = float(np.linalg.norm(truth.specific_force[0]))
    nav = strapdown(rec.acc, rec.gyr, t=rec.t, q0=truth.q[0], gravity=g)
    _, p = offset_drift(rotate(truth.q[0], acc.offset), rec.t[-1] - rec.t[0])
    np.testing.assert_allclose(nav.pos[-1], p, rtol=1e-9)


def test_simulated_white_noise_drift_over_seeds():
    sim = pytest.importorskip("imukit.sim")
    from imukit.sensors.models import IMUModel
    from imukit.sensors.presets import imu
    from imukit.sim.motions import static

    acc = imu("course").acc.only("noise")
    board = IMUModel(name="noise only", acc=acc, gyr=imu("course").gyr.ideal())
    ends = []
    for seed in range(40):
        rec, truth = sim.simulate(static(duration=20.0), board, rate_hz=RATE, rng=seed)
        g = float(np.linalg.norm(truth.specific_force[0]))
        ends.append(strapdown(rec.acc, None, t=rec.t, q0=truth.q[0], gravity=g).pos[-1])
    _, sp = white_noise_drift(acc.noise_density[0], 20.0, rate_hz=RATE)
    rms = np.sqrt(np.mean(np.square(ends)))
    assert rms == pytest.approx(sp, rel=4 / math.sqrt(2 * 120))  # 40 runs × 3 axes


def test_attitude_is_exact_for_a_rate_that_grows_linearly():
    # ω = α·t about z: the angle is α·t²/2; each step turning by the mean of its end rates is
    # exact here, while the rate at the step's start alone would lag by α·t·dt/2 (0.5° here).
    from imukit.analysis.drift import attitude
    from imukit.rotations import angle_between

    dt, alpha = 0.01, math.radians(10.0)  # 10 °/s²
    t = np.arange(0, 10.0 + dt / 2, dt)
    gyr = np.column_stack([np.zeros_like(t), np.zeros_like(t), alpha * t])
    q = attitude(gyr, dt)
    exact = from_axis_angle([0.0, 0.0, 1.0], alpha * t**2 / 2)
    # arccos near 1 resolves ~1e-6°; the start-rate rule would be 0.5° off
    assert np.degrees(angle_between(q, exact)).max() < 1e-4


def test_a_recording_without_channels_is_named_so_in_both_languages():
    # the Russian messages ended in an English "none" when the recording had no channel at all
    from imukit.analysis.allan import allan_recording
    from imukit.analysis.drift import strapdown_recording
    from imukit.errors import ImukitError
    from imukit.recording import Recording

    rec = Recording(np.arange(10) * 0.1)
    for call in (lambda: allan_recording(rec, "gyr"), lambda: strapdown_recording(rec)):
        with pytest.raises(ImukitError) as e:
            call()
        ru = e.value.text.render("ru")
        assert "none" not in ru and "канал" in ru, ru
