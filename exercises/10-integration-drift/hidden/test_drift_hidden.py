"""Instructor tests of exercise 10."""

import numpy as np

from imukit.course.expect import close
from imukit.course.student import student

integrate = student("drift").integrate


def test_initial_position_and_velocity():
    vel, pos = integrate(np.zeros(101), 0.1, v0=2.0, s0=-3.0)
    close(
        ("velocity with no acceleration", "скорость без ускорения"),
        vel,
        np.full(101, 2.0),
        1e-12,
        "m/s",
    )
    close(
        ("position after 10 s at 2 m/s from −3 m", "положение через 10 с при 2 м/с от −3 м"),
        pos[-1],
        17.0,
        1e-9,
        "m",
    )


def test_white_noise_random_walk_grows_like_sqrt_t():
    # Velocity random walk: std of v after T is σ·√(T·dt). 400 runs.
    rng = np.random.default_rng(10)
    sigma, dt, n = 0.1, 0.01, 1000
    v_end = np.array([integrate(rng.normal(0, sigma, n), dt)[0][-1] for _ in range(400)])
    close(
        ("std of the end velocity", "СКО конечной скорости"),
        v_end.std(),
        sigma * np.sqrt(n * dt * dt),
        0.25 * sigma * np.sqrt(n * dt * dt),
        "m/s",
    )
