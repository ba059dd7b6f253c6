"""Accelerometer calibration: the lecture's six-position fit, the orientation-free fit, poses."""

from __future__ import annotations

import gzip

import numpy as np
import pytest

from imukit.calib import fit_accel, fit_orientation_free, fit_six_position, local_gravity
from imukit.calib.accel import FACE_VECTORS, six_position_covariance
from imukit.calib.model import TriadCalibration
from imukit.calib.static import FACES
from imukit.calib.truth import true_calibration, upper_triangular
from imukit.errors import CalibrationError
from imukit.recording import Recording
from imukit.rotations import from_rotvec, to_matrix
from imukit.sensors.presets import imu
from imukit.sim import Earth, simulate, six_position

G = 9.81
MG = 9.80665e-3
TRUE = TriadCalibration.from_K(
    np.array([[1.02, 0.01, -0.005], [0.003, 0.98, 0.02], [-0.01, 0.004, 1.01]]),
    np.array([0.3, -0.2, 0.5]),
)
REFS = np.array([FACE_VECTORS[f] * G for f in FACES])


def _params(cal):
    return np.concatenate([cal.offset, cal.scale, cal.misalignment[~np.eye(3, dtype=bool)]])


def _unit(n, rng):
    u = rng.normal(size=(n, 3))
    return u / np.linalg.norm(u, axis=1, keepdims=True)


def poses_recording(model, directions, g, rng, dwell=8.0, move=2.0, rate=100.0):
    """A continuous recording: still in each gravity direction, smooth turns between (no gyro)."""
    parts = []
    for k, d in enumerate(directions):
        if k:
            a = directions[k - 1]
            s = 0.5 - 0.5 * np.cos(np.pi * np.linspace(0, 1, int(move * rate), endpoint=False))
            v = (1 - s)[:, None] * a + s[:, None] * d
            parts.append(v / np.linalg.norm(v, axis=1, keepdims=True))
        parts.append(np.repeat(d[None], int(dwell * rate), axis=0))
    f = np.vstack(parts) * g
    t = np.arange(len(f)) / rate
    return Recording(t, acc=model.measure(f, 1 / rate, rng), meta={"sample_rate_hz": rate})


def test_six_noise_free_faces_give_the_exact_parameters():
    cal = fit_six_position(TRUE.invert(REFS), gravity=G)
    assert np.allclose(_params(cal), _params(TRUE), atol=1e-12)
    assert cal.fit["method"] == "six-position" and cal.fit["n_samples"] == 6
    assert 1 <= cal.fit["condition_number"] < 20


def test_six_from_all_samples_agrees_with_the_fit_of_the_means():
    # They differ only by the errors-in-variables shrinkage of K, about σ²/g² with samples.
    rng = np.random.default_rng(3)
    sigma = 0.02
    raw = np.repeat(TRUE.invert(REFS), 200, axis=0) + rng.normal(0, sigma, (1200, 3))
    by_samples = fit_six_position(raw, gravity=G)
    means = raw.reshape(6, 200, 3).mean(axis=1)
    assert by_samples.fit["n_samples"] == 1200
    assert np.allclose(
        by_samples.C, fit_six_position(means, gravity=G).C, rtol=0, atol=5 * sigma**2 / G**2
    )


def test_more_than_six_positions_are_accepted():
    rng = np.random.default_rng(4)
    ref = np.vstack([REFS, _unit(10, rng) * G])
    cal = fit_six_position(TRUE.invert(ref), ref, gravity=G)
    assert np.allclose(cal.C, TRUE.C, atol=1e-10) and cal.fit["n_samples"] == 16


def test_six_covariance_matches_monte_carlo():
    # The derived first-order covariance of the LSQ estimate against 400 noisy repetitions.
    rng = np.random.default_rng(5)
    sigma, n = 0.02, 500
    raw = TRUE.invert(REFS)
    errs = [
        _params(fit_six_position(raw + rng.normal(0, sigma / np.sqrt(n), raw.shape), gravity=G))
        - _params(TRUE)
        for _ in range(400)
    ]
    mc = np.std(errs, axis=0)
    derived = np.sqrt(np.diag(six_position_covariance(raw, TRUE, sigma, n)))
    # 400 draws: the sample std is within ±3·(1/√800) ≈ ±11 % of the true one.
    assert np.all(np.abs(mc / derived - 1) < 0.15)


@pytest.mark.parametrize("drop", ["-y", "+x"])
def test_a_missing_face_is_named(drop):
    keep = [i for i, f in enumerate(FACES) if f != drop]
    with pytest.raises(CalibrationError, match=f"\\{drop}"):
        fit_six_position(TRUE.invert(REFS)[keep], gravity=G)


def test_one_orientation_and_nan_raise():
    raw = np.repeat(TRUE.invert(REFS[:1]), 6, axis=0)
    with pytest.raises(CalibrationError, match="independent orientations"):
        fit_six_position(raw, np.repeat(REFS[:1], 6, axis=0), gravity=G)
    bad = TRUE.invert(REFS)
    bad[2, 1] = np.nan
    with pytest.raises(CalibrationError, match="NaN"):
        fit_six_position(bad, gravity=G)
    with pytest.raises(CalibrationError, match="static poses"):
        fit_orientation_free(TRUE.invert(REFS), G)


def test_local_gravity():
    from imukit.sim.earth import gravity_at

    assert local_gravity() == pytest.approx(9.80665)
    assert local_gravity(latitude_deg=61.8) == pytest.approx(gravity_at(61.8, 0.0))
    assert 9.78 < local_gravity(latitude_deg=0) < local_gravity(latitude_deg=90) < 9.84
    with pytest.raises(CalibrationError):
        local_gravity(gravity=1.0)


@pytest.mark.slow
def test_sim_six_position_within_the_derived_3_sigma_over_seeds():
    acc = imu("course").acc.only("offset", "scale", "cross_axis", "alignment", "noise")
    board = imu("course").only("offset", "scale", "cross_axis", "alignment", "noise")
    truth = true_calibration(acc)
    sigma = acc.noise_density * np.sqrt(100.0)
    z = []
    for seed in range(20):
        rec, tr = simulate(six_position(dwell=6.0, transition=3.0), board, rate_hz=100.0, rng=seed)
        cal = fit_accel(rec, method="six", gravity=tr.gravity)
        n = np.array([cal.fit["face_samples"][f] for f in FACES], float)
        std = np.sqrt(
            np.diag(six_position_covariance(truth.invert(REFS / G * tr.gravity), truth, sigma, n))
        )
        z.append((_params(cal) - _params(truth)) / std)
    z = np.array(z)
    assert np.abs(z).max() < 4.5  # 240 values: P(any |z| > 4.5) < 0.2 %
    assert 0.6 < np.mean(z**2) < 1.5  # the bound is not loose either: mean z² ≈ 1 (±0.27 at 3σ)


def test_sim_reports_the_missing_face():
    board = imu("course").only("offset", "scale", "noise")
    rec, tr = simulate(six_position(dwell=5.0, faces=("+z", "-z", "+x", "-x", "+y")), board, rng=1)
    with pytest.raises(CalibrationError, match=r"5 of 6 faces \(face\(s\) -y missing"):
        fit_accel(rec, method="six", gravity=tr.gravity)


def test_orientation_free_is_under_half_a_mg_in_every_direction_from_24_poses():
    # 24 random poses of 15 s: noise-limited at ≈ 0.3 mg for this 290 µg/√Hz part (12 poses of
    # 8 s give ≈ 1 mg; benchmarks/calib.md has the table).
    rng = np.random.default_rng(11)
    model = imu("course").acc  # every typical error: noise, flicker, quantization, non-linearity
    rec = poses_recording(model, _unit(24, rng), G, rng, dwell=15.0)
    cal = fit_accel(rec, method="auto", gravity=G)
    assert cal.fit["method"] == "orientation-free" and cal.fit["n_segments"] >= 24
    ut = upper_triangular(true_calibration(model))
    f = _unit(2000, rng) * G
    quiet = model.without("noise", "flicker", "random_walk", "quantization")
    raw = quiet.measure(f, 0.01, 0)
    err = np.linalg.norm(
        cal.apply(raw)
        - ut.apply(quiet.only("offset", "scale", "cross_axis", "alignment").measure(f, 0.01, 0)),
        axis=1,
    )
    assert err.max() < 0.5 * MG
    assert cal.fit["norm_after"]["rms_error"] < 0.5 * MG < cal.fit["norm_before"]["rms_error"]


def test_orientation_free_rejects_poses_around_one_axis():
    rng = np.random.default_rng(2)
    ang = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    d = np.stack([np.cos(ang), np.sin(ang), np.zeros(12)], axis=1)  # all in the x-y plane
    with pytest.raises(CalibrationError, match="whole sphere"):
        fit_orientation_free(TRUE.invert(d * G) + rng.normal(0, 1e-3, (12, 3)), G)


def test_orientation_free_rejects_poses_on_one_cone():
    # a board tilted by 30° every way: a family of spheres fits, and the old bound (cond < 10⁶)
    # saved an offset 7 m/s² off along the cone's axis (benchmarks/calib_free_condition.py)
    rng = np.random.default_rng(3)
    az = rng.uniform(0, 2 * np.pi, 12)
    tilt = np.radians(30.0 + rng.normal(0, 2.0, 12))
    d = np.stack([np.sin(tilt) * np.cos(az), np.sin(tilt) * np.sin(az), np.cos(tilt)], axis=1)
    with pytest.raises(CalibrationError, match="one cone about an axis"):
        fit_orientation_free(TRUE.invert(d * G) + rng.normal(0, 2e-3, (12, 3)), G)


def test_tilted_faces_limit_the_six_position_fit_but_not_the_free_fit():
    # Six faces each 0.3° off level: the six-position fit takes the tilt for misalignment.
    rng = np.random.default_rng(7)
    tilt = np.radians(0.3)
    faces = []
    for i, f in enumerate(FACES):
        rv = rng.normal(size=3)
        rv[i // 2] = 0
        faces.append(to_matrix(from_rotvec(rv / np.linalg.norm(rv) * tilt)).T @ FACE_VECTORS[f] * G)
    raw = TRUE.invert(np.array(faces))
    six = fit_six_position(raw, gravity=G)
    u = _unit(2000, rng) * G
    err_six = np.abs(six.apply(TRUE.invert(u)) - u).max()
    assert 0.5 * G * tilt < err_six < 2.0 * G * tilt  # ≈ 1.1·g·tilt ≈ 5.7 mg at 0.3°
    free = fit_orientation_free(TRUE.invert(np.vstack([faces, _unit(12, rng) * G])), G)
    ut = upper_triangular(TRUE)
    assert np.abs(free.apply(TRUE.invert(u)) - ut.apply(TRUE.invert(u))).max() < 1e-6


def test_auto_takes_six_for_the_faces():
    board = imu("course").only("offset", "scale", "cross_axis", "noise")
    rec, tr = simulate(six_position(dwell=5.0), board, rng=2, earth=Earth())
    cal = fit_accel(rec, gravity=tr.gravity)
    assert cal.fit["method"] == "six-position"
    assert cal.fit["norm_after"]["rms_error"] < cal.fit["norm_before"]["rms_error"] / 100


def test_realdata_xsens_orientation_free(refdata):
    a = np.loadtxt(refdata / "imu_tk_xsens" / "xsens_acc.mat.txt.gz")
    rec = Recording(a[:, 0] - a[0, 0], acc=a[:, 1:4] - 32768.0)  # raw counts, centred
    cal = fit_accel(rec, method="free", gravity=9.81744)  # imu_tk's gravity for this data
    assert cal.fit["n_segments"] >= 30
    # After: |a| = g to 0.05 % over every still segment (before: 11 % in raw counts).
    assert cal.fit["norm_after"]["spread"] < 5e-4
    assert cal.fit["norm_after"]["rms_error"] < 0.5 * MG
    assert np.all(np.abs(cal.scale - 414) < 10)  # ≈ 4150 counts per g
    six = fit_accel(rec, method="six", gravity=9.81744)  # hand-placed faces: tilt-limited
    assert six.fit["norm_after"]["spread"] > 10 * cal.fit["norm_after"]["spread"]


def test_realdata_ncsu_six_faces_coarse(refdata):
    means = {}
    for f in FACES:
        name = {"+": "plus", "-": "minus"}[f[0]]
        with gzip.open(
            refdata / "ncsu_microstrain_6faces" / f"{f[1]}{name}_raw.csv.gz", "rt"
        ) as fh:
            d = np.genfromtxt(fh, delimiter=",", names=True)
        t = (d["timestamp_ns"] - d["timestamp_ns"][0]) * 1e-9
        first = t < 1.0
        means[f] = (
            np.array(
                [d["acc_x_g"][first].mean(), d["acc_y_g"][first].mean(), d["acc_z_g"][first].mean()]
            )
            * 9.80665
        )
    raw = np.array([means[f] for f in FACES])
    cal = fit_six_position(raw, gravity=9.80665)
    assert np.all(np.abs(cal.offset) < 0.05 * 9.81) and np.all(np.abs(cal.scale - 1) < 0.01)


def test_realdata_mpu6050_three_faces_name_the_missing_ones(refdata):
    # sunsided set 2 has three faces only; its accelerometer reads -1 g on the axis pointing up.
    d = refdata / "sunsided_mpu6050_hmc5883l"
    ts, accs, t0 = [], [], 0.0
    for name in (
        "static_z_up_mpu6050.csv.gz",
        "static_x_up_mpu6050.csv.gz",
        "static_y_down_mpu6050.csv.gz",
    ):
        a = np.loadtxt(d / name, delimiter=",", skiprows=1)
        n = len(a)
        ts.append(t0 + np.arange(n) / 99.2)  # host timestamps are bursty: use the mean rate
        accs.append(a[:, 1:4] * 9.80665)
        t0 = ts[-1][-1] + 1.0
    rec = Recording(np.concatenate(ts), acc=np.vstack(accs))
    with pytest.raises(CalibrationError, match=r"3 of 6 faces \(face\(s\) \+x, -y, \+z missing"):
        fit_accel(rec, method="auto")


def test_orientation_free_uncertainty_matches_monte_carlo():
    # The fit's own param_std (from J and the residual) against 300 noisy repetitions.
    rng = np.random.default_rng(12)
    ut = upper_triangular(TRUE)
    dirs = _unit(20, rng)
    raw = ut.invert(dirs * G)
    sigma = 2e-3
    names = ["Zx", "Zy", "Zz", "Kxx", "Kxy", "Kxz", "Kyy", "Kyz", "Kzz"]
    est, std = [], []
    for _ in range(300):
        cal = fit_orientation_free(raw + rng.normal(0, sigma, raw.shape), G)
        K = cal.K
        est.append(
            np.concatenate([cal.offset, [K[0, 0], K[0, 1], K[0, 2], K[1, 1], K[1, 2], K[2, 2]]])
        )
        std.append([cal.fit["param_std"][n] for n in names])
    truth = np.concatenate([ut.offset, ut.K[np.triu_indices(3)]])
    est = np.array(est)
    assert np.all(np.abs(est.mean(axis=0) - truth) < 4 * est.std(axis=0) / np.sqrt(300))  # unbiased
    assert np.all(np.abs(est.std(axis=0) / np.mean(std, axis=0) - 1) < 0.2)


def test_faces_that_are_not_level_are_warned_about():
    # the six-position fit on faces tilted by 8°: the residual says so, with the way out
    board = imu("course").only("offset", "scale", "noise")
    rec, tr = simulate(six_position(dwell=5.0), board, rng=2, earth=Earth())
    cal = fit_accel(rec, method="six", gravity=tr.gravity)
    assert not any("not level" in w["en"] for w in cal.fit.get("warnings", []))
    rng = np.random.default_rng(1)
    acc = rec.acc.copy()
    k = np.argmax(np.abs(acc), axis=1)
    face = k * 2 + (acc[np.arange(len(acc)), k] > 0)  # which face is up, sample by sample
    for f in np.unique(face):  # each face tilted its own 8°
        axis = rng.standard_normal(3)
        R = to_matrix(from_rotvec(np.radians(8.0) * axis / np.linalg.norm(axis)))
        acc[face == f] = acc[face == f] @ R.T
    cal = fit_accel(Recording(rec.t, acc=acc), method="six", gravity=tr.gravity)
    assert any("not level" in w["en"] for w in cal.fit.get("warnings", [])), cal.fit["residual_rms"]


def test_a_walks_stops_in_one_orientation_are_refused_by_the_free_fit():
    # a foot-mounted walk with stops: 17 still segments, all foot-flat; the free fit took them
    # for 17 poses and saved a scale of 0.003 (|a| still fitted to 7 mg)
    from imukit.sim.motions import walk

    rec, tr = simulate(walk(steps=200), "course", rate_hz=200, rng=3)
    with pytest.raises(CalibrationError, match=r"17 still segment\(s\) have 1;"):
        fit_accel(rec, method="free", gravity=tr.gravity)
    with pytest.raises(CalibrationError, match=r"1 of 6 faces"):
        fit_accel(rec, gravity=tr.gravity)
