"""Strapdown integration and how its errors grow: offsets, white noise, tilt, gyro offset.

Zero-velocity updates for a foot-mounted sensor are in :mod:`imukit.analysis.zupt`.

Frames and units (DESIGN.md): body axes of the sensor; navigation frame ENU (z up);
quaternions body → ENU; specific force in m/s² (at rest z up reads +g); angular rate
rad/s; velocity m/s; position m.

Integration scheme (what the analytic formulas below are exact for):
orientation q[k+1] = q[k] ⊗ exp(½·ω[k]·dt); navigation acceleration a[k] = R(q[k])·f[k] − g·ẑ;
velocity and position by the trapezoidal rule, v[0] = v0, p[0] = p0.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from imukit.errors import AnalysisError
from imukit.rotations import IDENTITY, integrate_rate, rotate
from imukit.units import G0

UP = np.array([0.0, 0.0, 1.0])


@dataclasses.dataclass
class Navigation:
    """The strapdown solution at each sample: t (N,) s, q (N, 4) body→ENU,
    accel (N, 3) ENU m/s² with gravity removed, vel (N, 3) m/s, pos (N, 3) m."""

    t: np.ndarray
    q: np.ndarray
    accel: np.ndarray
    vel: np.ndarray
    pos: np.ndarray


def check_triad(x: np.ndarray, name: str = "acc", rows: int | None = None) -> np.ndarray:
    """``x`` as an (N, 3) float array of finite values, N ≥ 2 (N = ``rows`` when given, one
    row per time stamp), or the error that says which of those it is not."""
    a = np.asarray(x, dtype=float)
    if rows is not None and (a.ndim != 2 or a.shape[1] != 3 or len(a) != rows):
        raise AnalysisError(
            f"{name} must be an (N, 3) array with one row per time stamp ({rows}), got {a.shape}",
            ru=f"{name} должен быть массивом (N, 3), по строке на отсчёт времени ({rows}), а его размер {a.shape}",
        )
    if a.ndim != 2 or a.shape[1] != 3:
        raise AnalysisError(
            f"{name} must be an (N, 3) array, got shape {a.shape}",
            ru=f"{name} должен быть массивом (N, 3), а его размер {a.shape}",
        )
    if len(a) < 2:
        raise AnalysisError(
            f"{name} has {len(a)} sample(s); integration needs at least 2",
            ru=f"в {name} отсчётов: {len(a)}; для интегрирования нужно хотя бы 2",
        )
    if not np.all(np.isfinite(a)):
        raise AnalysisError(
            f"{name} contains NaN or infinite values: remove or fill them first",
            ru=f"{name} содержит NaN или бесконечные значения: сначала удалите или заполните их",
        )
    return a


def cumtrapz(y: np.ndarray, dt: float | np.ndarray, initial=0.0) -> np.ndarray:
    """Cumulative trapezoidal integral along axis 0, starting at ``initial``; same length as y."""
    y = np.asarray(y, dtype=float)
    dt = np.asarray(dt, dtype=float)
    steps = 0.5 * (y[1:] + y[:-1]) * (dt if dt.ndim == 0 else dt[:, None] if y.ndim == 2 else dt)
    out = np.empty_like(y)
    out[0] = initial
    np.cumsum(steps, axis=0, out=out[1:])
    out[1:] += initial
    return out


def attitude(gyr: np.ndarray, dt: float | np.ndarray, q0=None) -> np.ndarray:
    """Orientation (N, 4) body→ENU at each sample from body rates (N, 3) rad/s, starting at q0.

    Each step turns by the mean of the rates at its two ends: second-order accurate, where the
    rate at the step's start alone would leave an error proportional to dt (a fast-pitching foot
    at 100 Hz drifted ~13 m over the dataset walk that way, ~2 m this way).
    """
    gyr = check_triad(gyr, "gyr")
    q0 = IDENTITY if q0 is None else np.asarray(q0, dtype=float)
    dt_arr = np.broadcast_to(np.asarray(dt, dtype=float), (len(gyr),))
    return integrate_rate(q0, 0.5 * (gyr[1:] + gyr[:-1]), dt_arr[:-1])


def strapdown(
    acc: np.ndarray,
    gyr: np.ndarray | None,
    rate_hz: float | None = None,
    t: np.ndarray | None = None,
    q0=None,
    v0=(0.0, 0.0, 0.0),
    p0=(0.0, 0.0, 0.0),
    gravity: float = G0,
    q: np.ndarray | None = None,
) -> Navigation:
    """Dead-reckon position from specific force ``acc`` (N, 3) m/s² and rate ``gyr`` (N, 3) rad/s.

    Give ``rate_hz`` or the sample times ``t`` (s). ``gyr`` None keeps the attitude q0
    (or uses the given ``q`` series). ``gravity`` (m/s²) is removed along ENU up.
    """
    acc = check_triad(acc)
    n = len(acc)
    if t is None:
        if not rate_hz or rate_hz <= 0:
            raise AnalysisError(
                "give the sample rate (rate_hz) or the sample times t",
                ru="укажите частоту отсчётов (rate_hz) или моменты отсчётов t",
            )
        t = np.arange(n) / float(rate_hz)
    t = np.asarray(t, dtype=float)
    if t.shape != (n,):
        raise AnalysisError(
            f"t has shape {t.shape}, expected ({n},)", ru=f"размер t {t.shape}, а нужен ({n},)"
        )
    dt = np.diff(t)
    if np.any(dt <= 0):
        raise AnalysisError(
            "time must increase from sample to sample",
            ru="время должно возрастать от отсчёта к отсчёту",
        )
    if q is None:
        if gyr is None:
            q = np.broadcast_to(
                IDENTITY if q0 is None else np.asarray(q0, dtype=float), (n, 4)
            ).copy()
        else:
            gyr = check_triad(gyr, "gyr")
            if len(gyr) != n:
                raise AnalysisError(
                    f"gyr has {len(gyr)} samples but acc has {n}",
                    ru=f"в gyr {len(gyr)} отсчётов, а в acc {n}",
                )
            q = attitude(gyr, np.append(dt, dt[-1]), q0)
    a_nav = rotate(q, acc) - gravity * UP
    vel = cumtrapz(a_nav, dt, np.asarray(v0, dtype=float))
    pos = cumtrapz(vel, dt, np.asarray(p0, dtype=float))
    return Navigation(t=t, q=q, accel=a_nav, vel=vel, pos=pos)


def strapdown_recording(rec, q0=None, gravity: float = G0) -> Navigation:
    """:func:`strapdown` on a Recording with acc (and gyr, if present)."""
    if rec.acc is None:
        have = ", ".join(rec.channels)
        raise AnalysisError(
            f"drift needs the acc channel, and this recording has only: {have}"
            if have
            else "drift needs the acc channel, and this recording has no channel at all",
            ru=f"для дрейфа нужен канал acc, а в этой записи есть только: {have}"
            if have
            else "для дрейфа нужен канал acc, а в этой записи нет ни одного канала",
        )
    return strapdown(rec.acc, rec.gyr, t=rec.t, q0=q0, gravity=gravity)


def level_attitude(acc_mean) -> np.ndarray:
    """The tilt (roll, pitch; yaw 0) that makes the mean specific force point up: a quaternion."""
    f = np.asarray(acc_mean, dtype=float)
    norm = np.linalg.norm(f)
    if norm == 0:
        raise AnalysisError(
            "the mean acceleration is zero: the accelerometer is not reading gravity",
            ru="среднее ускорение равно нулю: акселерометр не видит силу тяжести",
        )
    f = f / norm
    axis = np.cross(f, UP)
    s = np.linalg.norm(axis)
    angle = math.atan2(s, float(np.dot(f, UP)))
    if s < 1e-15:
        return IDENTITY.copy() if angle < 1 else np.array([0.0, 1.0, 0.0, 0.0])
    half = angle / 2
    return np.concatenate([[math.cos(half)], math.sin(half) * axis / s])


# --- analytic growth --------------------------------------------------------------------


def offset_drift(offset, t):
    """(velocity m/s, position m) after ``t`` s of a constant acceleration offset (m/s²): b·t, ½·b·t²."""
    b = np.asarray(offset, dtype=float)
    t = np.asarray(t, dtype=float)
    return b * t, 0.5 * b * t**2


def offset_for_drift(distance, t):
    """The constant offset (m/s²) that drifts ``distance`` m in ``t`` s: b = 2·s/t²."""
    return 2.0 * np.asarray(distance, dtype=float) / np.asarray(t, dtype=float) ** 2


def white_noise_drift(density, t, rate_hz: float | None = None):
    """Standard deviations (σ_v m/s, σ_p m) of velocity and position from white accel noise.

    ``density`` N in m/s²/√Hz (= m/s/√s; per-sample σ = N·√rate). Continuous time:
    σ_v = N·√t, σ_p = N·√(t³/3). With ``rate_hz``, the exact values for this module's
    trapezoidal integration at k = t·rate steps:
    σ_v² = N²·dt·(k − ½), σ_p² = N²·dt³·[((2k − 1)/4)² + (k − 1)k(2k − 1)/6 + 1/16].
    """
    n = np.asarray(density, dtype=float)
    t = np.asarray(t, dtype=float)
    if rate_hz is None:
        return n * np.sqrt(t), n * np.sqrt(t**3 / 3.0)
    dt = 1.0 / rate_hz
    k = np.round(t * rate_hz)
    var_v = n**2 * dt * np.where(k > 0, k - 0.5, 0.0)
    var_p = (
        n**2
        * dt**3
        * np.where(k > 0, ((2 * k - 1) / 4) ** 2 + (k - 1) * k * (2 * k - 1) / 6 + 1 / 16, 0.0)
    )
    return np.sqrt(var_v), np.sqrt(var_p)


def tilt_drift(tilt_rad, t, gravity: float = G0):
    """(velocity, position) from a constant tilt error θ: gravity leaks g·sin θ sideways."""
    leak = gravity * np.sin(np.asarray(tilt_rad, dtype=float))
    return offset_drift(leak, t)


def gyro_bias_drift(bias_rad_s, t, gravity: float = G0):
    """(tilt rad, velocity, position) from a constant gyro bias about a level axis.

    The tilt grows as θ = b·t; the gravity leak g·sin θ integrates to
    v = g·(1 − cos bt)/b ≈ ½·g·b·t², p = g·(t − sin(bt)/b)/b ≈ g·b·t³/6.
    """
    b = np.asarray(bias_rad_s, dtype=float)
    t = np.asarray(t, dtype=float)
    theta = b * t
    with np.errstate(divide="ignore", invalid="ignore"):
        v = np.where(b == 0, 0.0, gravity * (1 - np.cos(theta)) / np.where(b == 0, 1, b))
        p = np.where(
            b == 0,
            0.0,
            gravity * (t - np.sin(theta) / np.where(b == 0, 1, b)) / np.where(b == 0, 1, b),
        )
    return theta, v, p
