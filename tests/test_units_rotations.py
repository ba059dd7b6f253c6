"""Units at the edges and the one rotation convention (Hamilton, w first, body -> ENU)."""

from __future__ import annotations

import numpy as np
import pytest

from imukit import rotations as rot
from imukit import units
from imukit.errors import ImukitError


def test_units_convert_to_si_and_back():
    assert units.to_si(1.0, "g") == pytest.approx(9.80665)
    assert units.to_si(80.0, "mg") == pytest.approx(0.784532)
    assert units.to_si(180.0, "deg/s") == pytest.approx(np.pi)
    assert units.to_si(1.0, "G") == pytest.approx(100.0)  # 1 gauss = 100 µT
    assert units.to_si(1013.25, "hPa") == pytest.approx(101325.0)
    assert units.from_si(units.to_si(3.3, "mbar"), "hPa") == pytest.approx(3.3)
    assert units.to_si(300.0, "K") == pytest.approx(26.85)
    assert units.convert(1.0, "deg/sqrt(h)", "deg/s/sqrt(Hz)") == pytest.approx(1 / 60)


def test_unknown_and_mismatched_units_raise():
    with pytest.raises(ImukitError, match="unknown unit"):
        units.to_si(1.0, "furlong")
    with pytest.raises(ImukitError, match="cannot convert"):
        units.convert(1.0, "g", "deg/s")


def test_quaternion_rotates_body_into_nav_frame():
    # a yaw of +90° (counter-clockwise about up) takes body x (forward) to north (ENU y)
    q = rot.from_euler(0.0, 0.0, np.pi / 2)
    np.testing.assert_allclose(rot.rotate(q, [1.0, 0.0, 0.0]), [0.0, 1.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(rot.to_matrix(q) @ [1.0, 0, 0], [0.0, 1.0, 0.0], atol=1e-15)
    assert rot.heading(q) == pytest.approx(0.0, abs=1e-12)  # facing north


def test_hamilton_product_composes_rotations():
    a = rot.from_axis_angle([0, 0, 1], np.pi / 2)
    b = rot.from_axis_angle([1, 0, 0], np.pi / 2)
    v = np.array([0.0, 1.0, 0.0])
    np.testing.assert_allclose(
        rot.rotate(rot.multiply(a, b), v), rot.rotate(a, rot.rotate(b, v)), atol=1e-15
    )


def test_matrix_and_euler_round_trips():
    rng = np.random.default_rng(3)
    q = rot.normalize(rng.normal(size=(1000, 4)))
    np.testing.assert_allclose(rot.from_matrix(rot.to_matrix(q)), q, atol=1e-12)
    e = rot.to_euler(q)
    np.testing.assert_allclose(rot.angle_between(rot.from_euler(*e.T), q), 0.0, atol=1e-7)
    rv = rot.to_rotvec(q)
    np.testing.assert_allclose(rot.angle_between(rot.from_rotvec(rv), q), 0.0, atol=1e-7)


def test_integrate_rate_is_exact_for_a_constant_rate():
    rate = np.tile([0.0, 0.0, np.radians(10.0)], (900, 1))  # 10 °/s for 9 s
    q = rot.integrate_rate(rot.IDENTITY, rate, 0.01)
    assert np.degrees(rot.to_euler(q[-1])[2]) == pytest.approx(90.0, abs=1e-9)


@pytest.mark.parametrize("seed", range(3))
def test_tilt_to_up_turns_a_vector_onto_up_without_a_turn_about_it(seed):
    from imukit.rotations import rotate, tilt_to_up

    rng = np.random.default_rng(seed)
    for v in [*rng.normal(size=(200, 3)), np.array([0.0, 0.0, 2.0]), np.array([0.0, 0.0, -3.0])]:
        q = tilt_to_up(v)
        assert np.allclose(rotate(q, v / np.linalg.norm(v)), [0.0, 0.0, 1.0], atol=1e-12)
        assert abs(q[3]) < 1e-15  # a horizontal axis: the heading is left alone
