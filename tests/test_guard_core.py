"""Guards for the foundation: units, the rotation helpers and Recording, each checked
against an independent reference (matrix algebra, closed forms), so a wrong sign,
factor or frame in any one of them fails here."""

from __future__ import annotations

import numpy as np
import pytest

from imukit import rotations as rot
from imukit import units
from imukit.errors import DataFormatError
from imukit.io.reader import load
from imukit.recording import Recording, RecordingWriter


def _random_quaternions(n: int, seed: int) -> np.ndarray:
    return rot.normalize(np.random.default_rng(seed).normal(size=(n, 4)))


def test_kelvin_converts_both_ways():
    assert units.from_si(25.0, "K") == pytest.approx(298.15, abs=1e-12)
    assert units.convert(0.0, "C", "K") == pytest.approx(273.15, abs=1e-12)
    assert units.convert(units.convert(-40.0, "C", "K"), "K", "C") == pytest.approx(-40.0)


def test_random_walk_units_are_per_root_hour():
    # 1 m/s/√h = 1 m/s / √(3600 s) = 1/60 m/s/√s; likewise 60 °/√h = 1 °/s/√Hz
    assert units.to_si(1.0, "m/s/sqrt(h)") == pytest.approx(1 / 60, rel=1e-12)
    assert units.to_si(60.0, "deg/sqrt(h)") == pytest.approx(units.to_si(1.0, "deg/s/sqrt(Hz)"))
    assert units.convert(60.0, "m/s/sqrt(h)", "m/s^2/sqrt(Hz)") == pytest.approx(1.0)


def test_hamilton_product_is_the_matrix_product_for_general_rotations():
    p, q = _random_quaternions(200, 1), _random_quaternions(200, 2)
    np.testing.assert_allclose(
        rot.to_matrix(rot.multiply(p, q)),
        rot.to_matrix(p) @ rot.to_matrix(q),
        atol=1e-12,
    )
    # the unit table: i·j = k, j·k = i, k·i = j (Hamilton, not the JPL order)
    i, j, k = np.eye(4)[1], np.eye(4)[2], np.eye(4)[3]
    np.testing.assert_array_equal(rot.multiply(i, j), k)
    np.testing.assert_array_equal(rot.multiply(j, k), i)
    np.testing.assert_array_equal(rot.multiply(k, i), j)


def test_rotate_agrees_with_the_matrix_for_general_rotations():
    q = _random_quaternions(200, 3)
    v = np.random.default_rng(4).normal(size=(200, 3))
    np.testing.assert_allclose(
        rot.rotate(q, v), np.einsum("nij,nj->ni", rot.to_matrix(q), v), atol=1e-12
    )
    np.testing.assert_allclose(rot.rotate_inverse(q, rot.rotate(q, v)), v, atol=1e-12)


def test_angle_between_is_the_rotation_angle():
    for angle in (1e-3, 0.3, 1.0, 3.0):
        q = rot.from_axis_angle([0.2, -0.5, 0.8], angle)
        assert rot.angle_between(rot.IDENTITY, q) == pytest.approx(angle, rel=1e-6)
        assert np.linalg.norm(rot.to_rotvec(q)) == pytest.approx(angle, rel=1e-9)


def test_integrate_rate_applies_body_rates_on_the_right():
    # Start yawed 90°, then turn about the BODY x axis: the result is q0 ⊗ Rx(θ), which
    # differs from Rx(θ) ⊗ q0 (a navigation-frame rate) by a full 2θ-sized rotation.
    q0 = rot.from_axis_angle([0, 0, 1], np.pi / 2)
    rate = np.tile([np.radians(30.0), 0.0, 0.0], (300, 1))  # 30 °/s for 3 s = 90°
    q = rot.integrate_rate(q0, rate, 0.01)
    want = rot.multiply(q0, rot.from_axis_angle([1, 0, 0], np.pi / 2))
    assert rot.angle_between(q[-1], want) < 1e-9
    # a general start and a rate about all three axes, against the closed form
    q0 = _random_quaternions(1, 5)[0]
    w = np.array([0.3, -0.2, 0.5])
    q = rot.integrate_rate(q0, np.tile(w, (500, 1)), 0.002)
    assert rot.angle_between(q[-1], rot.multiply(q0, rot.from_rotvec(w * 1.0))) < 1e-9


def test_sample_rate_without_metadata_ignores_a_gap():
    # 100 Hz with one 5 s dropout: the median step is the sampling period; a mean is not
    t = np.concatenate([np.arange(200) * 0.01, 7.0 + np.arange(200) * 0.01])
    rec = Recording(t, acc=np.zeros((400, 3)))
    assert rec.sample_rate == pytest.approx(100.0, rel=1e-9)
    assert rec.dt == pytest.approx(0.01, rel=1e-9)


def test_validate_refuses_a_repeated_timestamp():
    rec = Recording(np.array([0.0, 0.01, 0.01, 0.02]), acc=np.zeros((4, 3)))
    with pytest.raises(DataFormatError, match="sample 2"):
        rec.validate()


def test_streamed_recording_keeps_ten_significant_digits(tmp_path):
    path = tmp_path / "stream.csv"
    acc = np.array([[0.0123456789, -9.80665123, 1.23456789e-5], [1.0, 2.0, 3.0]])
    with RecordingWriter(path, ["acc", "temp"], {"sample_rate_hz": 100.0}) as w:
        for i, a in enumerate(acc):
            w.write(i * 0.01, acc=a, temp=25.123456789)
    rec = load(path)
    np.testing.assert_allclose(rec.acc, acc, rtol=1e-9)
    np.testing.assert_allclose(rec.temp, 25.123456789, rtol=1e-9)
    np.testing.assert_allclose(rec.t, [0.0, 0.01], atol=1e-12)
