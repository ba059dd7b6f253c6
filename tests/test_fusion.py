"""Fusion filters: conventions, simulator truth, bias estimates, rejections, batch = stream."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from imukit import rotations
from imukit.errors import DataFormatError, ImukitError
from imukit.fusion import (
    FILTERS,
    Flag,
    Madgwick,
    Mahony,
    make_filter,
    orientation_from_acc_mag,
    roll_pitch,
    run,
    run_batch,
    tilt_compensated_heading,
)
from imukit.recording import Recording
from imukit.units import G0

FUSION = ("complementary", "mahony", "madgwick")
B_NAV = np.array([0.0, 20.0, -40.0])  # ENU field: north and down, dip 63.4°


def _still(q_true, n=500, rate=100.0, field=B_NAV):
    """A noise-free recording at rest in orientation q_true (body -> ENU)."""
    acc = rotations.rotate_inverse(q_true, np.array([0.0, 0.0, G0]))
    mag = rotations.rotate_inverse(q_true, field)
    t = np.arange(n) / rate
    return Recording(
        t,
        acc=np.tile(acc, (n, 1)),
        gyr=np.zeros((n, 3)),
        mag=np.tile(mag, (n, 1)),
        meta={"sample_rate_hz": rate},
    )


def _sim(motion, errors=("noise",), rate=100.0, seed=1, gyr=None):
    from imukit.sensors.presets import imu
    from imukit.sim import simulate

    model = imu("course").only(*errors)
    if gyr is not None:
        model = dataclasses.replace(model, gyr=gyr)
    return simulate(motion, model, rate_hz=rate, rng=seed)


# --- conventions ----------------------------------------------------------------------------
def test_z_up_at_rest_reading_plus_g_is_level():
    roll, pitch = roll_pitch(np.array([0.0, 0.0, G0]))
    assert roll == pytest.approx(0.0) and pitch == pytest.approx(0.0)
    o = run(_still(rotations.IDENTITY, n=300), "madgwick")  # past the high-gain start
    assert np.degrees(rotations.angle_between(o.q[-1], rotations.IDENTITY)) < 0.05


def test_upside_down_is_a_half_turn_in_roll_or_pitch():
    acc = np.array([0.0, 0.0, -G0])
    roll, pitch = roll_pitch(acc)
    assert abs(roll) == pytest.approx(math.pi)
    assert pitch == pytest.approx(0.0, abs=1e-12)


def test_nose_up_pitch_reads_minus_g_on_x():
    q = rotations.from_euler(0.0, math.radians(30.0), 0.0)
    acc = rotations.rotate_inverse(q, np.array([0.0, 0.0, G0]))
    assert acc[0] == pytest.approx(-G0 * 0.5)
    assert np.degrees(roll_pitch(acc)[1]) == pytest.approx(30.0)


@pytest.mark.parametrize("heading_deg", [0.0, 45.0, 90.0, 200.0])
def test_heading_is_zero_at_north_and_clockwise(heading_deg):
    # yaw is counter-clockwise from east: heading h means yaw = 90° − h
    q = rotations.from_euler(0.2, -0.3, math.radians(90.0 - heading_deg))
    acc = rotations.rotate_inverse(q, np.array([0.0, 0.0, G0]))
    mag = rotations.rotate_inverse(q, B_NAV)
    assert np.degrees(tilt_compensated_heading(acc, mag)) == pytest.approx(
        heading_deg % 360, abs=1e-9
    )
    q_est = orientation_from_acc_mag(acc, mag)
    assert np.degrees(rotations.angle_between(q_est, q)) < 1e-6
    for name in FILTERS:
        o = run(_still(q, n=200), name)
        diff = (np.degrees(rotations.heading(o.q[-1])) - heading_deg + 180.0) % 360.0 - 180.0
        assert abs(diff) < 0.05, name


def test_declination_turns_magnetic_into_true_heading():
    decl = 11.5
    # the body x axis points to magnetic north, which lies 11.5° east of true north
    q_true = rotations.from_euler(0.0, 0.0, math.radians(90.0 - decl))
    field_true = rotations.rotate(rotations.from_euler(0.0, 0.0, math.radians(-decl)), B_NAV)
    rec = _still(q_true, n=200, field=field_true)
    assert np.degrees(tilt_compensated_heading(rec.acc[0], rec.mag[0])) == pytest.approx(
        0.0, abs=1e-9
    )
    assert np.degrees(tilt_compensated_heading(rec.acc[0], rec.mag[0], decl)) == pytest.approx(decl)
    for name in FUSION:
        o = run(rec, name, declination_deg=decl)
        assert np.degrees(rotations.angle_between(o.q[-1], q_true)) < 0.05, name


def test_output_is_unit_hamilton_w_first_with_non_negative_w():
    o = run(_still(rotations.from_euler(2.5, 0.4, -2.0), n=30), "mahony")
    assert np.allclose(np.linalg.norm(o.q, axis=1), 1.0)
    assert (o.q[:, 0] >= 0).all()


# --- against the simulator's truth ----------------------------------------------------------
def test_static_tilt_error_matches_the_accelerometer_noise():
    from imukit.sim.motions import static

    rec, truth = _sim(static(30.0, heading_deg=30.0))
    sigma_a = float(np.std(rec.acc[:, 0] - truth.specific_force[:, 0]))
    o = run(rec, "tilt", declination_deg=11.5)
    e = rotations.to_euler(o.q) - rotations.to_euler(truth.q)
    # per-sample tilt noise = σ_a / g in each of roll and pitch
    expect = sigma_a / G0
    assert np.std(e[:, 0]) == pytest.approx(expect, rel=0.15)
    assert np.std(e[:, 1]) == pytest.approx(expect, rel=0.15)
    # the fusion filters average it down by far
    for name in FUSION:
        o = run(rec, name, declination_deg=11.5)
        err = rotations.angle_between(o.q, truth.q)[len(rec) // 3 :]
        assert np.sqrt(np.mean(err**2)) < 0.5 * expect * 4, name


@pytest.mark.parametrize("motion", ["turntable", "tumble"])
def test_filters_track_truth_through_rotations(motion):
    from imukit.sim import motions

    m = (
        motions.turntable(rate_dps=90.0, rest=2.0)
        if motion == "turntable"
        else motions.tumble(40.0)
    )
    rec, truth = _sim(m)
    # the start's one-sample heading error (~σ_mag / B_horizontal ≈ 1.5°) decays slowly: the
    # field's weight beside gravity (mag_weight, tuned on BROAD) is small
    limits = {"gyro": 1.0, "complementary": 2.0, "mahony": 2.5, "madgwick": 1.5}
    for name, lim in limits.items():
        # the integrator gets the true start: it tests the integration, not one noisy acc/mag sample
        start = {"q0": truth.q[0]} if name == "gyro" else {}
        o = run(rec, name, declination_deg=11.5, **start)
        err = np.degrees(rotations.angle_between(o.q, truth.q))
        assert np.sqrt(np.mean(err**2)) < lim, (name, float(np.sqrt(np.mean(err**2))))


def test_constant_rotation_integrates_to_the_exact_angle():
    # 90°/s about z for 4 s from level: 360°, noise-free, back to the start
    n, rate = 400, 100.0
    rec = _still(rotations.IDENTITY, n=n, rate=rate)
    rec = rec.replace(gyr=np.tile([0.0, 0.0, math.radians(90.0)], (n, 1)), mag=None)
    o = run(rec, "gyro")
    yaw = np.unwrap(rotations.to_euler(o.q)[:, 2])
    assert np.degrees(yaw[-1] - yaw[0]) == pytest.approx(90.0 * (n - 1) / rate, abs=1e-9)


# --- gyro bias ------------------------------------------------------------------------------
def test_mahony_integral_converges_to_the_gyro_bias():
    from imukit.sensors.presets import imu
    from imukit.sim.motions import static

    bias = np.radians([0.5, -0.7, 0.9])
    gyr = dataclasses.replace(imu("course").gyr.only("noise"), offset=bias)
    rec, _ = _sim(static(120.0, heading_deg=10.0), gyr=gyr)
    # rest_gain=1: at rest a 10× kp would leave the integral a 10× smaller error to work on
    f = Mahony(kp=2.0, motion_bias_ki=0.2, rest_bias=False, rest_gain=1.0, declination_deg=11.5)
    o = run(rec, f)
    noise = float(np.std(rec.gyr[:, 0] - bias[0]))
    # heading is seen through the field only (weight cos²(dip) = 7 % at 74.5°): strong gains so it settles in 120 s; the integral averages the noise over ~kp/ki = 10 s
    tol = 4 * noise / math.sqrt(10 * 100) + math.radians(0.01)
    assert np.abs(o.bias - bias).max() < tol, np.degrees(o.bias)


def test_at_rest_bias_estimate_converges():
    from imukit.sensors.presets import imu
    from imukit.sim.motions import static

    bias = np.radians([0.5, -0.7, 0.9])
    gyr = dataclasses.replace(imu("course").gyr.only("noise"), offset=bias)
    rec, _ = _sim(static(30.0), gyr=gyr)
    o = run(rec, "madgwick", declination_deg=11.5)
    assert o.fraction(Flag.AT_REST) > 0.8
    assert np.degrees(np.abs(o.bias - bias)).max() < 0.02


# --- Madgwick's field objective, exactly as in the paper -------------------------------------
def test_madgwick_step_follows_the_paper_gradient():
    rng = np.random.default_rng(3)
    q = rotations.normalize(rng.normal(size=4))
    q_true = rotations.normalize(q + 0.05 * rng.normal(size=4))
    a = rotations.rotate_inverse(q_true, [0.0, 0.0, 1.0])
    m = rotations.rotate_inverse(q_true, B_NAV / np.linalg.norm(B_NAV))
    # the paper's objective with b from the current estimate (held constant)
    from imukit.fusion.base import from_enu

    q_int = from_enu(q, 0.0)
    h = rotations.rotate(q_int, m)
    b = np.array([np.hypot(h[0], h[1]), 0.0, h[2]])

    def cost(p):
        R = rotations.to_matrix(p / np.linalg.norm(p)) * np.dot(p, p)  # the paper's polynomial form
        fg = R.T @ [0.0, 0.0, 1.0] - a
        fb = R.T @ b - m
        return 0.5 * (fg @ fg + fb @ fb)

    eps = 1e-7
    grad = np.array(
        [(cost(q_int + eps * e) - cost(q_int - eps * e)) / (2 * eps) for e in np.eye(4)]
    )
    beta, dt = 0.1, 0.01
    expect = q_int - beta * grad / np.linalg.norm(grad) * dt
    expect = expect / np.linalg.norm(expect)
    f = Madgwick(
        beta=beta,
        init_s=0.0,
        rest_bias=False,
        q0=q,
        acc_rejection=math.inf,
        mag_rejection_norm=math.inf,
        mag_rejection_dip_deg=math.inf,
        # the paper's filter: the raw accelerometer, the whole field at gravity's weight
        acc_tau_s=0.0,
        heading_only_mag=False,
        mag_weight=1.0,
    )
    f.update([0.0, 0.0, 0.0], a * G0, m * 45.0, dt=dt)
    got = from_enu(f.q, 0.0)
    got = got * np.sign(got[0] * expect[0])
    assert np.allclose(got, expect, atol=1e-8)


# --- rejection and flags ---------------------------------------------------------------------
def test_acceleration_spike_is_rejected_and_tilt_holds():
    rec = _still(rotations.IDENTITY, n=600)
    acc = rec.acc.copy()
    acc[300:400, 0] += 8.0  # a 0.8 g push sideways for 1 s
    o = run(rec.replace(acc=acc), "madgwick")
    rejected = (o.flags & Flag.ACC_REJECTED) != 0
    assert rejected[300:400].all() and not rejected[150:300].any()
    assert np.degrees(rotations.angle_between(o.q[399], rotations.IDENTITY)) < 0.05


@pytest.mark.parametrize("name", FUSION)
def test_magnetic_disturbance_is_rejected_and_heading_holds(name):
    q = rotations.from_euler(0.0, 0.0, math.radians(30.0))
    rec = _still(q, n=1000)
    mag = rec.mag.copy()
    mag[400:800] += [25.0, -10.0, 5.0]  # a magnet nearby for 4 s
    on = run(rec.replace(mag=mag), name)
    off = run(
        rec.replace(mag=mag), name, mag_rejection_norm=math.inf, mag_rejection_dip_deg=math.inf
    )
    rejected = (on.flags & Flag.MAG_REJECTED) != 0
    assert rejected[400:800].all() and not rejected[200:400].any()
    assert np.degrees(rotations.angle_between(on.q[799], q)) < 0.05
    assert np.degrees(rotations.angle_between(off.q[799], q)) > 5.0


def test_references_are_learned_during_initialisation():
    rec = _still(rotations.IDENTITY, n=300)
    f = make_filter("madgwick")
    run(rec, f)
    norm, dip = f.references
    assert norm == pytest.approx(np.linalg.norm(B_NAV))
    assert dip == pytest.approx(math.degrees(math.atan2(40.0, 20.0)))
    o = run(rec, "madgwick")
    assert (o.flags[:50] & Flag.INITIALISING).all() and not (
        o.flags[150:] & Flag.INITIALISING
    ).any()


# --- streaming and batch agree with run ------------------------------------------------------
def test_streaming_update_equals_run():
    from imukit.sim.motions import tumble

    rec, _ = _sim(tumble(12.0))
    o = run(rec, "mahony")
    f = Mahony()
    for i in range(len(rec)):
        q = f.update(rec.gyr[i], rec.acc[i], rec.mag[i], dt=0.01)
    assert np.allclose(q, o.q[-1], atol=1e-12)


@pytest.mark.parametrize("name", ["gyro", "mahony", "madgwick"])
def test_batch_equals_streaming(name):
    from imukit.sim.motions import tumble

    recs = [_sim(tumble(10.0), seed=s)[0] for s in (1, 2, 3)]
    stack = {c: np.stack([getattr(r, c) for r in recs]) for c in ("gyr", "acc", "mag")}
    b = run_batch(stack["gyr"], stack["acc"], stack["mag"], 0.01, name)
    for k, r in enumerate(recs):
        o = run(r, name)
        err = np.abs(o.q - b.q[k]).max()
        # Madgwick's normalised gradient turns rounding near convergence into a jitter of β·dt
        assert err < (0.03 * 0.01 if name == "madgwick" else 1e-9), (name, err)
        assert (o.flags == b.flags[k]).all()
        assert np.allclose(o.bias, b.bias[k], atol=1e-9)


def test_batch_refuses_bad_shapes_and_nan():
    g = np.zeros((2, 10, 3))
    with pytest.raises(DataFormatError):
        run_batch(g, np.zeros((2, 9, 3)))
    a = np.tile([0.0, 0.0, G0], (2, 10, 1))
    a[1, 3, 2] = np.nan
    with pytest.raises(DataFormatError):
        run_batch(g, a)
    with pytest.raises(ImukitError):
        run_batch(g, np.abs(a), filter="tilt")


# --- bad input -------------------------------------------------------------------------------
def test_update_skips_a_nan_sample_with_a_flag():
    f = Madgwick()
    q0 = f.update([0, 0, 0], [0, 0, G0], [0, 20, -40], dt=0.01)
    q1 = f.update([0, math.nan, 0], [0, 0, G0], [0, 20, -40], dt=0.01)
    assert f.flags == Flag.INVALID and np.allclose(q0, q1)
    f.update([0, 0, 0], [0, 0, G0], [math.nan, 20, -40], dt=0.01)
    assert f.flags & Flag.NO_MAG


def test_run_needs_gyr_and_acc_and_finite_data():
    rec = _still(rotations.IDENTITY, n=20)
    with pytest.raises(DataFormatError, match="gyr"):
        run(rec.replace(gyr=None), "madgwick")
    acc = rec.acc.copy()
    acc[5, 1] = np.nan
    with pytest.raises(DataFormatError, match="NaN"):
        run(rec.replace(acc=acc), "madgwick")
    with pytest.raises(ImukitError, match="unknown filter"):
        run(rec, "kalman")
    with pytest.raises(ImukitError, match="unknown setting"):
        run(rec, "madgwick", gain=3)


def test_orientation_csv_round_trip(tmp_path):
    from imukit.fusion import load_orientation

    o = run(_still(rotations.from_euler(0.1, 0.2, 0.3), n=30), "complementary")
    path = o.save(tmp_path / "o.csv")
    header = path.read_text().splitlines()[2]
    assert header == "t,qw,qx,qy,qz,roll_deg,pitch_deg,yaw_deg"
    back = load_orientation(path)
    assert np.allclose(back.q, o.q, atol=1e-8)
    table = np.loadtxt(path, delimiter=",", comments="#", skiprows=3)
    assert np.allclose(
        table[-1, 5:], [math.degrees(0.1), math.degrees(0.2), math.degrees(0.3)], atol=1e-5
    )


def test_an_orientation_file_keeps_the_recordings_clock_start(tmp_path):
    from imukit.fusion import load_orientation

    rec = _still(rotations.IDENTITY, n=30)
    rec = rec.replace(
        meta={**rec.meta, "time_origin_s": 1679068247.616, "start_utc": "2023-03-17T15:50:47.616Z"}
    )
    back = load_orientation(run(rec, "madgwick").save(tmp_path / "o.csv"))
    assert back.meta["time_origin_s"] == 1679068247.616
    assert back.meta["start_utc"] == "2023-03-17T15:50:47.616Z"
    # a logger's own clock, in no stated zone, is kept as such (and not passed off as UTC)
    local = {"local_origin_s": 1787080932.5, "start_local": "2026-08-18T21:22:12.500"}
    rec = _still(rotations.IDENTITY, n=30)
    rec = rec.replace(meta={**rec.meta, **local})
    back = load_orientation(run(rec, "madgwick").save(tmp_path / "l.csv"))
    assert {k: back.meta[k] for k in local} == local and "start_utc" not in back.meta


def test_gravity_reference_is_the_accelerometers_own_rest_norm():
    # a 4 % scale error would put every sample outside a ±3 % window around the nominal g
    rec = _still(rotations.IDENTITY, n=400)
    o = run(rec.replace(acc=rec.acc * 1.04), "complementary", acc_rejection=0.03)
    assert o.fraction(Flag.ACC_REJECTED) == 0.0
    far = run(rec.replace(acc=rec.acc * 1.2), "complementary", acc_rejection=0.03)
    assert (far.flags[150:] & Flag.ACC_REJECTED).all()


def test_broad_error_split_into_heading_and_inclination():
    from imukit.fusion.evaluate import broad_errors

    rng = np.random.default_rng(5)
    q_ref = rotations.normalize(rng.normal(size=(200, 4)))
    # a 10° error about the vertical, applied in the earth frame: all heading, no inclination
    yaw10 = rotations.from_axis_angle([0.0, 0.0, 1.0], math.radians(10.0))
    r = broad_errors(rotations.multiply(yaw10, q_ref), q_ref)
    assert r["total_rmse_deg"] == pytest.approx(10.0)
    assert r["heading_rmse_deg"] == pytest.approx(10.0)
    assert r["inclination_rmse_deg"] == pytest.approx(0.0, abs=1e-5)
    tilt5 = rotations.from_axis_angle([1.0, 1.0, 0.0], math.radians(5.0))
    r = broad_errors(rotations.multiply(tilt5, q_ref), q_ref, mask=np.arange(200) < 100)
    assert r["inclination_rmse_deg"] == pytest.approx(5.0)
    assert r["heading_rmse_deg"] == pytest.approx(0.0, abs=1e-5)


def test_integrate_gyro_and_tilt_angle():
    from imukit.fusion import integrate_gyro, tilt_angle

    q = integrate_gyro(rotations.IDENTITY, np.tile([math.radians(45.0), 0.0, 0.0], (100, 1)), 0.02)
    assert q.shape == (101, 4)
    assert np.degrees(rotations.to_euler(q[-1])[0]) == pytest.approx(90.0)
    acc = rotations.rotate_inverse(q[-1], [0.0, 0.0, G0])
    assert np.degrees(tilt_angle(acc)) == pytest.approx(90.0)


def test_six_axis_heading_comes_from_the_gyro_only():
    q = rotations.from_euler(0.0, 0.0, math.radians(40.0))
    rec = _still(q, n=300)
    rec = rec.replace(gyr=np.tile([0.0, 0.0, math.radians(10.0)], (300, 1)))
    # without a field a steady turn about the vertical looks exactly like a gyro offset at
    # rest (steady gyro, steady acc): the rest detector would learn it, so it is off here
    o = run(rec, "madgwick", use_mag=False, rest_bias=False)
    assert (o.flags & Flag.NO_MAG).all()
    # starts at yaw 0 relative to magnetic north (heading unknown), then turns 10°/s for 2.99 s
    turned = np.degrees(np.unwrap(rotations.to_euler(o.q)[:, 2]))
    assert turned[-1] - turned[0] == pytest.approx(29.9, abs=0.05)


@pytest.mark.parametrize("name", ["mahony", "madgwick"])
def test_magnetic_recovery_adopts_a_new_place(name):
    # at 4 s the board is carried (without turning) to where the field is 15 % stronger and dips 8° more
    q = rotations.from_euler(0.0, 0.0, math.radians(30.0))
    new_field = rotations.rotate(
        rotations.from_axis_angle([1.0, 0.0, 0.0], math.radians(-8.0)), B_NAV * 1.15
    )
    rec = _still(q, n=1200)
    mag = rec.mag.copy()
    mag[400:] = rotations.rotate_inverse(q, new_field)
    rec = rec.replace(mag=mag)
    never = run(rec, name)
    assert (never.flags[400:] & Flag.MAG_REJECTED).all()
    # by default a new field is adopted only when seen steady while turning (20 °/s); here
    # the board does not turn, so allow it without turning, after 2 s
    new = {"mag_new_s": 2.0, "mag_new_min_gyr_dps": 0.0}
    back = run(rec, name, **new)
    rejected = (back.flags & Flag.MAG_REJECTED) != 0
    assert rejected[400:599].all() and not rejected[603:].any()
    b = run_batch(rec.gyr[None], rec.acc[None], rec.mag[None], 0.01, name, **new)
    assert (b.flags[0] == back.flags).all()
    assert np.degrees(rotations.angle_between(back.q[-1], q)) < 0.1


# --- the teaching filters' accelerometer low-pass and heading-only field ---------------------
def _tilt_deg(o) -> np.ndarray:
    up = rotations.rotate_inverse(o.q, np.array([0.0, 0.0, 1.0]))
    return np.degrees(np.arccos(np.clip(up[:, 2], -1.0, 1.0)))


@pytest.mark.parametrize("name", FUSION)
def test_back_and_forth_acceleration_does_not_tilt_a_level_board(name):
    # level, not turning, shaken ±3 m/s² along x at 1 Hz (|a| within 5 % of g: not rejected)
    rec = _still(rotations.IDENTITY, n=3000)
    acc = rec.acc.copy()
    acc[:, 0] += 3.0 * np.sin(2.0 * np.pi * rec.t)
    rec = rec.replace(acc=acc)
    after = rec.t >= 5.0
    low = _tilt_deg(run(rec, name))[after].max()
    raw = _tilt_deg(run(rec, name, acc_tau_s=0.0))[after].max()
    assert low < 0.5 and raw > 4.0 * low, (name, low, raw)


@pytest.mark.parametrize("name", FUSION)
def test_a_bent_field_turns_the_heading_never_the_tilt(name):
    # after 5 s the field turns 8° about north (its norm and dip stay: the detector lets it
    # through; its heading moves 16°): a level board that trusts the whole field tilts (the
    # papers' b = [b_x, 0, b_z] follows a dip change, not this); its horizontal part only turns it
    rec = _still(rotations.IDENTITY, n=2000)
    mag = rec.mag.copy()
    bent = rotations.rotate(rotations.from_axis_angle([0.0, 1.0, 0.0], math.radians(8.0)), mag[0])
    mag[500:] = bent
    rec = rec.replace(mag=mag)
    kw = {"rest_bias": False}  # the bent field is no reason to learn a bias
    level = _tilt_deg(run(rec, name, **kw)).max()
    assert level < 0.05, (name, level)
    if name != "complementary":  # its blend never had a tilt from the field
        whole = _tilt_deg(run(rec, name, heading_only_mag=False, mag_weight=1.0, **kw)).max()
        assert whole > 0.5, (name, whole)
