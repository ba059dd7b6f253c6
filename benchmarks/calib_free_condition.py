"""Where the orientation-free accelerometer fit stops being determined (accel.FREE_MAX_CONDITION).

For pose sets of each kind (12 random orientations over the sphere, over one half, 9 or 10 over the
sphere; 12 on one cone about an axis, tilted by about the same angle every way), 200 runs each of
readings with offset (0.1, −0.2, 0.3) m/s², scale 1.01 and white noise σ per pose mean, fitted with
the bound lifted: the condition number's 5th/50th/95th percentile, the offset error's 50th/95th, and
the share the bound refuses. ``python benchmarks/calib_free_condition.py`` (about 20 s).
"""

from __future__ import annotations

import numpy as np

from imukit.calib import accel
from imukit.errors import CalibrationError

G = 9.81
Z = np.array([0.1, -0.2, 0.3])
RUNS = 200


def _sphere(rng, n):
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1)[:, None]


def _half(rng, n=12):
    u = _sphere(rng, n)
    u[:, 2] = np.abs(u[:, 2])
    return u


def _cone(rng, tilt_deg, n=12):
    az = rng.uniform(0, 2 * np.pi, n)
    t = np.radians(tilt_deg + rng.normal(0, 2.0, n))
    return np.c_[np.sin(t) * np.cos(az), np.sin(t) * np.sin(az), np.cos(t)]


KINDS = {
    "12 over the sphere": lambda r: _sphere(r, 12),
    "10 over the sphere": lambda r: _sphere(r, 10),
    "9 over the sphere": lambda r: _sphere(r, 9),
    "12 over one half": _half,
    **{f"12 on a {a}° cone": (lambda r, a=a: _cone(r, a)) for a in (10, 30, 45, 60, 80)},
}


def main() -> None:
    bound = accel.FREE_MAX_CONDITION
    accel.FREE_MAX_CONDITION = np.inf  # measure every fit; the spread and rank checks still refuse
    rng = np.random.default_rng(5)
    print(
        f"| poses | σ, m/s² | cond p5 / p50 / p95 | offset error p50 / p95, m/s² | refused by {bound:g} | refused by the other checks |"
    )
    print("|---|---:|---|---|---:|---:|")
    for name, make in KINDS.items():
        for sigma in (0.002, 0.02):
            cond, err, other = [], [], 0
            for _ in range(RUNS):
                u = make(rng)
                raw = u * G * 1.01 + Z + rng.normal(0, sigma, u.shape)
                try:
                    cal = accel.fit_orientation_free(raw, G)
                except CalibrationError:
                    other += 1
                    continue
                cond.append(cal.fit["condition_number"])
                err.append(np.abs(np.asarray(cal.offset) - Z).max())
            c, e = np.array(cond), np.array(err)
            if len(c):
                pc = " / ".join(f"{x:.3g}" for x in np.percentile(c, [5, 50, 95]))
                pe = " / ".join(f"{x:.2g}" for x in np.percentile(e, [50, 95]))
                refused = f"{np.mean(c > bound):.0%}"
            else:
                pc = pe = refused = "—"
            print(f"| {name} | {sigma:g} | {pc} | {pe} | {refused} | {other / RUNS:.0%} |")
    accel.FREE_MAX_CONDITION = bound


if __name__ == "__main__":
    main()
