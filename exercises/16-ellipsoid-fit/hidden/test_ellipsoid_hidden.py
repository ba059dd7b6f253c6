"""Instructor tests of exercise 16: an exact, noise-free ellipsoid."""

import numpy as np

from imukit.course.expect import close
from imukit.course.student import student

ellipsoid = student("ellipsoid")
calibrate = ellipsoid.calibrate
fit_ellipsoid = ellipsoid.fit_ellipsoid


def test_exact_ellipsoid():
    rng = np.random.default_rng(160)
    u = rng.normal(size=(400, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    soft = np.array([[1.2, 0.1, 0.0], [0.1, 0.8, 0.05], [0.0, 0.05, 1.0]])
    centre = np.array([10.0, -5.0, 30.0])
    m = u @ soft.T * 50.0 + centre
    c, w = fit_ellipsoid(m)
    close(("centre", "центр"), c, centre, 1e-6, "µT")
    close("|W (m − c)|", np.linalg.norm(calibrate(m, c, w, 1.0), axis=1), np.ones(400), 1e-6)
    close(
        (
            "W (m − c) gives back the sphere's directions",
            "W (m − c) возвращает направления на сфере",
        ),
        calibrate(m, c, w, 1.0),
        u,
        1e-6,
    )


def test_calibrated_to_the_local_field():
    rng = np.random.default_rng(161)
    u = rng.normal(size=(300, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    m = u * np.array([40.0, 55.0, 50.0]) + np.array([-3.0, 8.0, 1.0])
    c, w = fit_ellipsoid(m)
    close(
        ("|calibrated| at a 51.5 µT field", "|после калибровки| при поле 51,5 мкТл"),
        np.linalg.norm(calibrate(m, c, w, 51.5), axis=1),
        np.full(300, 51.5),
        1e-6,
        "µT",
    )
