"""Guards for the calibration pieces that the fit-level tests cannot see: the g-sensitivity
term's orientation, the algebraic sphere fit on its own (the guided capture's coverage gauge uses
it unrefined), the magnetometer fit's reported uncertainty, and the thermal correction's level
and range."""

from __future__ import annotations

import numpy as np
import pytest

from imukit.calib import ThermalCalibration, TriadCalibration
from imukit.calib.lsq import sphere_algebraic
from imukit.calib.mag import fit_mag


def test_g_sensitivity_is_subtracted_as_g_times_f():
    G = np.array([[0.0, 2e-3, -1e-3], [5e-4, 0.0, 3e-3], [-2e-3, 1e-3, 0.0]])  # not symmetric
    cal = TriadCalibration(
        offset=[0.01, -0.02, 0.005],
        scale=[1.01, 0.99, 1.02],
        misalignment=np.eye(3),
        sensor="gyr",
        units="rad/s",
        g_sensitivity=G,
    )
    rng = np.random.default_rng(2)
    x = rng.normal(0.0, 0.5, size=(20, 3))
    f = rng.normal(0.0, 9.8, size=(20, 3))
    want = (x - cal.offset - f @ G.T) @ cal.K.T
    np.testing.assert_allclose(cal.apply(x, accel=f), want, rtol=1e-12, atol=1e-15)


def test_sphere_algebraic_finds_the_exact_centre_and_radius():
    rng = np.random.default_rng(4)
    u = rng.normal(size=(40, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    centre, radius = np.array([25.0, -40.0, 12.0]), 48.0
    c, r = sphere_algebraic(centre + radius * u)
    np.testing.assert_allclose(c, centre, atol=1e-9)
    assert r == pytest.approx(radius, rel=1e-12)


@pytest.mark.slow
def test_ellipsoid_hard_iron_std_matches_its_scatter_over_seeds():
    # param_std[:3] is the centre's standard deviation (µT); over 200 noise draws the
    # scatter of the fitted centre must agree with it. With 200 draws the sample std is
    # good to 1/√400 = 5 % per axis; ±20 % is four of those.
    W = np.array([[1.1, 0.05, 0.0], [0.05, 0.95, 0.02], [0.0, 0.02, 1.0]])
    centre = np.array([20.0, -10.0, 5.0])
    Winv = np.linalg.inv(W)
    centres, stds = [], []
    for seed in range(200):
        rng = np.random.default_rng(seed)
        u = rng.normal(size=(300, 3))
        u /= np.linalg.norm(u, axis=1, keepdims=True)
        m = (50.0 * u) @ Winv.T + centre + rng.normal(0.0, 0.5, size=(300, 3))
        cal = fit_mag(m, method="ellipsoid", field_ut=50.0)
        centres.append(cal.offset)
        stds.append(cal.fit["param_std"][:3])
    ratio = np.std(centres, axis=0, ddof=1) / np.sqrt(np.mean(np.square(stds), axis=0))
    np.testing.assert_allclose(ratio, 1.0, atol=0.2)


def _thermal() -> ThermalCalibration:
    offset = np.array([[0.05, 2e-3, 1e-5], [-0.03, -1e-3, 0.0], [0.1, 5e-4, -2e-5]])  # Z(τ)
    gain = np.array([[1.0, 1e-4, 0.0], [1.0, -5e-5, 1e-6], [1.0, 2e-4, 0.0]])  # k(τ)
    return ThermalCalibration("acc", "m/s^2", 25.0, offset, gain, (0.0, 50.0))


def test_thermal_correction_brings_readings_to_what_they_read_at_t_ref():
    cal = _thermal()
    x_ref = np.array([[0.3, -0.2, 9.9], [9.7, 0.1, -0.2], [-0.1, -9.8, 0.4]])
    np.testing.assert_allclose(
        cal.apply(x_ref, np.full(3, 25.0)), x_ref, atol=1e-15
    )  # t_ref: as is
    for T in (2.0, 18.0, 47.0):
        tau = np.full(3, T - 25.0)
        z = cal.offset_at(np.full(3, T))
        k = cal.gain_at(np.full(3, T))
        np.testing.assert_allclose(
            z, cal.offset @ np.power.outer(tau[0], [0, 1, 2]) * np.ones((3, 1))
        )
        raw = z + k * (x_ref - cal.offset[:, 0])  # the model: what the sensor reads at T
        np.testing.assert_allclose(cal.apply(raw, np.full(3, T)), x_ref, atol=1e-12)


def test_thermal_model_holds_its_end_values_outside_the_fitted_range():
    cal = _thermal()
    for outside, edge in ((80.0, 50.0), (-30.0, 0.0)):
        np.testing.assert_array_equal(cal.offset_at([outside]), cal.offset_at([edge]))
        np.testing.assert_array_equal(cal.gain_at([outside]), cal.gain_at([edge]))


def test_static_detection_threshold_is_k_times_the_noise_variance():
    # 100 Hz, 1 g on z; the second half has three times the noise (nine times the variance).
    # With k = 4 the noisy half is moving and the quiet half still; a 1 s window's variance is
    # good to about 8 %, far from either side of the threshold.
    from imukit.calib.static import static_mask

    rng = np.random.default_rng(11)
    n = 6000
    t = np.arange(n) / 100.0
    sigma = np.where(np.arange(n) < n // 2, 0.01, 0.03)[:, None]
    acc = np.array([0.0, 0.0, 9.80665]) + rng.normal(size=(n, 3)) * sigma
    mask = static_mask(t, acc, k=4.0)
    assert mask[200 : n // 2 - 200].mean() > 0.99
    assert mask[n // 2 + 200 : -200].mean() < 0.01
