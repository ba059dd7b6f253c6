"""Magnetometer calibration never makes real data worse (issue 13, part 5).

With poor sphere coverage only what the samples determine is fitted (the hard iron; the field
strength from the data); a saved calibration keeps the data's field strength (median |m| within
2 % of the raw one, unless the field is given) and never widens the spread of |m|.
"""

from __future__ import annotations

import gzip

import numpy as np
import pytest

from imukit.calib.mag import fit_mag
from imukit.calib.model import warnings_in
from imukit.errors import CalibrationError


def _norms(m):
    n = np.linalg.norm(m, axis=1)
    return float(np.median(n)), float(n.std() / n.mean())


def _cap(n: int, half_angle_deg: float, rng) -> np.ndarray:
    """n random directions within half_angle_deg of a random axis."""
    z = rng.uniform(np.cos(np.radians(half_angle_deg)), 1.0, n)
    phi = rng.uniform(0.0, 2 * np.pi, n)
    u = np.column_stack([np.sqrt(1 - z**2) * np.cos(phi), np.sqrt(1 - z**2) * np.sin(phi), z])
    return u @ np.linalg.qr(rng.normal(size=(3, 3)))[0].T


def _cap_recording(seed: int = 5, half_angle_deg: float = 35.0) -> np.ndarray:
    """A 45 µT field seen over a cap (9 % of the sphere), a little soft and hard iron, 0.3 µT noise."""
    rng = np.random.default_rng(seed)
    u = _cap(800, half_angle_deg, rng)
    soft = np.diag([1.03, 0.98, 1.0])
    return u @ soft.T * 45.0 + np.array([1.0, -2.0, 0.5]) + rng.normal(0, 0.3, u.shape)


def test_a_cap_fits_the_hard_iron_only_and_keeps_the_field_strength():
    m = _cap_recording()
    cal = fit_mag(m)
    (med0, spread0), (med1, spread1) = _norms(m), _norms(cal.apply(m))
    assert cal.fit["method"] == "sphere" and cal.fit["coverage"] < 0.25
    assert cal.fit["held_directions"] >= 1
    assert any("too little of the sphere" in w for w in warnings_in(cal.fit))
    assert abs(med1 / med0 - 1) < 0.02  # the whole sphere fit made it 46.9 µT from 42.6 (+10 %)
    assert spread1 <= spread0
    assert np.all(np.abs(cal.misalignment - np.eye(3)) < 1e-12)  # no soft iron from a cap


def test_a_full_sphere_holds_nothing():
    rng = np.random.default_rng(2)
    u = rng.normal(size=(2000, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    m = u * 45.0 + np.array([10.0, -5.0, 20.0]) + rng.normal(0, 0.3, u.shape)
    cal = fit_mag(m, "sphere")
    assert "held_directions" not in cal.fit
    assert np.allclose(cal.offset, [10, -5, 20], atol=0.1)
    assert cal.fit["field_ut"] == pytest.approx(45.0, rel=2e-3)


def test_a_given_field_sets_the_strength():
    m = _cap_recording()
    cal = fit_mag(m, field_ut=50.0)
    assert _norms(cal.apply(m))[0] == pytest.approx(50.0, rel=0.02)
    assert not cal.fit["field_estimated"]


def _windows(m: np.ndarray, fractions=(0.05, 0.1, 0.25), starts=(0.1, 0.5, 0.8)):
    n = len(m)
    for frac in fractions:
        length = max(int(frac * n), 50)
        for s in starts:
            a = int(s * (n - length))
            yield f"{frac:.0%}@{s}", m[a : a + length]


def _saved_never_widens(m: np.ndarray) -> int:
    """Fit every window; each calibration that is not refused leaves |m| no less uniform."""
    saved = 0
    for label, w in _windows(m):
        try:
            cal = fit_mag(w)
        except CalibrationError:
            continue
        saved += 1
        assert _norms(cal.apply(w))[1] <= _norms(w)[1] * (1 + 1e-9), label
    return saved


def test_real_hmc5883l_windows_never_widen_the_spread(refdata):
    d = np.genfromtxt(
        refdata / "sunsided_mpu6050_hmc5883l" / "full_sphere_hmc5883l.csv",
        delimiter=",",
        names=True,
    )
    m = np.column_stack([d["mag_x_gauss"], d["mag_y_gauss"], d["mag_z_gauss"]]) * 100.0  # µT
    assert _saved_never_widens(m) >= 4


def test_real_wagonwheel_windows_never_widen_the_spread(refdata):
    m = np.loadtxt(refdata / "mag_wagonwheel_unknown_sensor" / "data.csv", delimiter=",")[:, 1:]
    assert _saved_never_widens(m) >= 3


@pytest.mark.slow
@pytest.mark.parametrize(
    "trial", ["02_undisturbed_slow_rotation_B.csv.gz", "07_undisturbed_fast_rotation_B.csv.gz"]
)
def test_real_broad_partial_windows_keep_the_field_strength(realdata, trial):
    # BROAD's magnetometer in an undisturbed room: its raw |m| is the field (no large hard iron).
    path = realdata / "broad" / trial
    if not path.is_file():
        pytest.skip(f"{trial} is not in {realdata / 'broad'}")
    with gzip.open(path, "rt") as fh:
        b = np.genfromtxt(
            fh, delimiter=",", names=True, usecols=("mag_x_uT", "mag_y_uT", "mag_z_uT")
        )
    m = np.column_stack([b["mag_x_uT"], b["mag_y_uT"], b["mag_z_uT"]])[::4]
    fitted = 0
    for label, w in _windows(m, fractions=(0.02, 0.05, 0.1, 0.25)):
        try:
            cal = fit_mag(w)
        except CalibrationError:
            continue
        fitted += 1
        (med0, spread0), (med1, spread1) = _norms(w), _norms(cal.apply(w))
        assert abs(med1 / med0 - 1) <= 0.02, f"{label}: median |m| {med0:.2f} -> {med1:.2f} µT"
        assert spread1 <= spread0 * (1 + 1e-9), label
    assert fitted >= 6
