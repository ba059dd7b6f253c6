"""Accuracy against optical ground truth, the way BROAD computes it.

Laidig, Caruso, Cereatti, Seel, "BROAD — A Benchmark for Robust Inertial Orientation
Estimation", Data 6(7), 2021 (github.com/dlaidig/broad, example_code/broad_utils.py):
the error quaternion in the earth frame is q_err = q_imu ⊗ q_ref*; the total error is
its rotation angle, the heading error 2·atan(|z/w|), the inclination error
2·acos(√(w² + z²)); each RMSE is taken over the samples of the movement phase only.
The dataset's reference is already expressed in ENU (the authors aligned the optical
frame), so no heading offset is removed, as in BROAD's own evaluation.

Other optical references (``align_reference``) come in the markers' own frames: the
rotation from the sensor to the marker body is found from the gyro against the rates of the
reference (a least-squares fit of the two sets of rate vectors, Kabsch/Wahba), the vertical
of the camera frame from the accelerometer, and the heading offset between the camera frame
and magnetic north, which no sensor-side quantity fixes, is removed per filter as the circular
mean of its heading error (``remove_heading_offset``).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from imukit import rotations
from imukit.errors import DataFormatError
from imukit.fusion.run import run
from imukit.io.columns import REFERENCE_COLUMNS
from imukit.io.reader import load
from imukit.recording import Recording

BROAD_RATE_HZ = 285.7142857142857


@dataclasses.dataclass
class BroadTrial:
    """One BROAD trial: the IMU recording, the optical reference and the movement mask."""

    name: str
    rec: object  # imukit.recording.Recording with gyr, acc, mag
    q_ref: np.ndarray  # (N, 4) body -> ENU, NaN where the markers were lost
    movement: np.ndarray  # (N,) bool


def load_broad_trial(path: str | Path) -> BroadTrial:
    """Read a BROAD trial CSV (see realdata/broad/SOURCE.txt for the columns) with the input
    layer, which keeps the optical reference in ``rec.extra`` (``reference_of``)."""
    path = Path(path)
    rec = load(path)
    if not (has_reference(rec) and {"acc", "gyr", "mag"} <= set(rec.channels)):
        raise DataFormatError(
            "not a BROAD trial CSV: missing columns t_s, gyr_*, acc_*, mag_*, opt_*, movement",
            path=path,
            ru="это не CSV-файл опыта BROAD: нет столбцов t_s, gyr_*, acc_*, mag_*, opt_*, movement",
        )
    q_ref, movement = reference_of(rec, rec.t)
    name = path.name.split(".")[0]
    rec.meta.update(sample_rate_hz=BROAD_RATE_HZ, source=f"broad:{path.name}")
    return BroadTrial(name, rec, q_ref, movement)


def error_angles(q_est: np.ndarray, q_ref: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per-sample (total, heading, inclination) errors, rad, of q_est against q_ref (N, 4).

    From the earth-frame error q_err = q_est ⊗ q_ref*: total = its angle, heading = its
    part about the vertical, inclination = the rest (well defined at any attitude).
    """
    q_est = np.asarray(q_est, dtype=float)
    q_ref = np.asarray(q_ref, dtype=float)
    e = rotations.multiply(
        q_est / np.linalg.norm(q_est, axis=-1, keepdims=True),
        rotations.conjugate(q_ref / np.linalg.norm(q_ref, axis=-1, keepdims=True)),
    )
    e = e / np.linalg.norm(e, axis=-1, keepdims=True)
    total = 2 * np.arccos(np.clip(np.abs(e[..., 0]), 0, 1))
    with np.errstate(divide="ignore", invalid="ignore"):
        head = 2 * np.arctan(np.abs(e[..., 3] / e[..., 0]))
    incl = 2 * np.arccos(np.clip(np.sqrt(e[..., 0] ** 2 + e[..., 3] ** 2), 0, 1))
    return total, head, incl


def broad_errors(
    q_est: np.ndarray, q_ref: np.ndarray, mask: np.ndarray | None = None
) -> dict[str, float]:
    """Total / heading / inclination RMSE (°) of q_est against q_ref (N, 4) over ``mask``."""
    total, head, incl = error_angles(q_est, q_ref)
    if mask is None:
        mask = np.ones(len(total), dtype=bool)

    def rmse(x):
        return float(np.degrees(np.sqrt(np.nanmean(x[mask] ** 2))))

    return {
        "total_rmse_deg": rmse(total),
        "heading_rmse_deg": rmse(head),
        "inclination_rmse_deg": rmse(incl),
    }


def evaluate_broad(trial: BroadTrial, filter: str = "madgwick", **settings) -> dict[str, float]:
    """Run a filter on a BROAD trial (start from the first acc/mag sample) and score it."""
    o = run(trial.rec, filter, **settings)
    return broad_errors(o.q, trial.q_ref, trial.movement)


def has_reference(rec: Recording) -> bool:
    """Whether a recording carries an optical reference in BROAD's columns (opt_q*, movement):
    the reader keeps them in ``rec.extra``, and ``apply``/``import`` write them back."""
    return set(REFERENCE_COLUMNS) <= set(rec.extra)


def reference_of(rec: Recording, t) -> tuple[np.ndarray, np.ndarray]:
    """The optical reference ``rec`` carries (``has_reference``) at the times ``t`` (N,) s:
    (q_ref (N, 4), movement (N,) bool), matched by time stamp (the fused part may be one
    segment of it); NaN and False where ``rec`` has no such stamp or the markers were lost."""
    x = rec.extra
    q_all = np.column_stack([x[c] for c in REFERENCE_COLUMNS[:4]])
    moving = np.isfinite(x["movement"]) & (x["movement"] != 0)
    t = np.asarray(t, dtype=float)
    k = np.clip(np.searchsorted(rec.t, t), 0, len(rec.t) - 1)
    same = np.abs(rec.t[k] - t) <= 1e-6
    q = np.where(same[:, None], q_all[k], np.nan)
    return q, same & moving[k]


def broad_trials(folder: str | Path) -> list[BroadTrial]:
    """Every trial CSV in a folder (realdata/broad), sorted by name."""
    files = sorted(Path(folder).glob("*.csv.gz"))
    if not files:
        raise DataFormatError(
            "no BROAD trial files (*.csv.gz) here",
            path=folder,
            ru="здесь нет файлов опытов BROAD (*.csv.gz)",
        )
    return [load_broad_trial(f) for f in files]


# --- references in their own frames ------------------------------------------------------


def reference_at(t_ref, q_ref, t) -> np.ndarray:
    """The reference orientation (N, 4) at times ``t`` by slerp between its samples; NaN
    outside its span and next to a lost sample (the reference is never extrapolated)."""
    t_ref = np.asarray(t_ref, dtype=float)
    q_ref = rotations.normalize(np.asarray(q_ref, dtype=float))
    t = np.asarray(t, dtype=float)
    k = np.searchsorted(t_ref, t, side="right") - 1
    inside = (k >= 0) & (k < len(t_ref) - 1) | (t == t_ref[-1])
    k = np.clip(k, 0, len(t_ref) - 2)
    q0, q1 = q_ref[k], q_ref[k + 1]
    q1 = np.where(np.sum(q0 * q1, axis=-1, keepdims=True) < 0, -q1, q1)
    u = (t - t_ref[k]) / (t_ref[k + 1] - t_ref[k])
    step = rotations.to_rotvec(rotations.multiply(rotations.conjugate(q0), q1))
    q = rotations.multiply(q0, rotations.from_rotvec(u[:, None] * step))
    q[~inside] = np.nan
    return q


def body_rates(t, q) -> np.ndarray:
    """Angular rate (N, 3) rad/s in the body frame of an orientation series, by central
    differences (one-sided at the ends)."""
    t = np.asarray(t, dtype=float)
    q = np.asarray(q, dtype=float)
    i0 = np.r_[0, np.arange(len(t) - 2), len(t) - 2]
    i1 = np.r_[1, np.arange(2, len(t)), len(t) - 1]
    rel = rotations.multiply(rotations.conjugate(q[i0]), q[i1])
    return rotations.to_rotvec(rel) / (t[i1] - t[i0])[:, None]


def sensor_to_body(gyr, rates, min_rate: float = 0.2) -> np.ndarray:
    """The fixed rotation (quaternion) from the sensor frame to the reference's body frame
    that best maps the gyro's rates onto the reference's (N, 3 each, rad/s), by Kabsch over
    the samples where the reference turns faster than ``min_rate`` rad/s. The gyro's offset
    is its mean where the reference stands still (0.02 rad/s), when it does."""
    gyr = np.asarray(gyr, dtype=float)
    rates = np.asarray(rates, dtype=float)
    speed = np.linalg.norm(rates, axis=1)
    still = np.isfinite(speed) & (speed < 0.02)
    if still.sum() >= 10:
        gyr = gyr - gyr[still].mean(axis=0)
    use = np.isfinite(speed) & (speed > min_rate)
    if use.sum() < 10:
        raise DataFormatError(
            "the reference hardly turns: the sensor's mounting on the markers cannot be found",
            ru="эталон почти не поворачивается: нельзя найти, как датчик стоит на маркерах",
        )
    h = gyr[use].T @ rates[use]
    u, _, vt = np.linalg.svd(h)
    d = np.sign(np.linalg.det(vt.T @ u.T))
    return rotations.from_matrix(vt.T @ np.diag([1.0, 1.0, d]) @ u.T)


def reference_lag(t, gyr, t_ref, q_ref, max_lag: float = 0.5) -> float:
    """The shift (s) to add to the reference's time stamps that best lines up the magnitude of
    its angular rate with the gyro's (magnitudes do not depend on the mounting): a 10 ms grid
    over ±``max_lag``, then 0.5 ms steps around the best."""
    t = np.asarray(t, dtype=float)
    t_ref = np.asarray(t_ref, dtype=float)
    w = np.linalg.norm(gyr, axis=1)
    r = np.linalg.norm(body_rates(t_ref, q_ref), axis=1)
    ok_ref = np.isfinite(r)

    def score(lag):
        x = np.interp(t, t_ref[ok_ref] + lag, r[ok_ref], left=np.nan, right=np.nan)
        ok = np.isfinite(x)
        return np.corrcoef(w[ok], x[ok])[0, 1] if ok.sum() > 10 else -np.inf

    coarse = np.arange(-max_lag, max_lag + 1e-9, 0.01)
    best = coarse[np.argmax([score(x) for x in coarse])]
    fine = best + np.arange(-0.01, 0.01 + 1e-9, 0.0005)
    return float(fine[np.argmax([score(x) for x in fine])])


def align_reference(rec: Recording, t_ref, q_ref, lag: float = 0.0) -> np.ndarray:
    """An optical reference (marker body -> camera frame, sampled at ``t_ref``) turned into
    the sensor's orientation (sensor -> a frame with z up) at the recording's times; its
    heading is still the camera's (see ``remove_heading_offset``)."""
    q_body = reference_at(np.asarray(t_ref, dtype=float) + lag, q_ref, rec.t)
    q_s = sensor_to_body(rec.gyr, body_rates(rec.t, q_body))
    q_sensor = rotations.multiply(q_body, q_s)
    ok = np.all(np.isfinite(q_sensor), axis=1)
    # over a bounded motion the accelerations average out: the mean specific force is up
    up = np.mean(rotations.rotate(q_sensor[ok], rec.acc[ok]), axis=0)
    return rotations.multiply(rotations.tilt_to_up(up), q_sensor)


def remove_heading_offset(q_est, q_ref, mask=None) -> np.ndarray:
    """``q_ref`` turned about the vertical by the circular mean (over ``mask``) of the
    heading error of ``q_est`` against it: the constant offset between the reference's
    heading and magnetic north (or the start heading, without a magnetometer)."""
    e = rotations.multiply(q_est, rotations.conjugate(q_ref))
    psi = 2 * np.arctan2(e[:, 3], e[:, 0])
    ok = np.isfinite(psi) if mask is None else np.isfinite(psi) & mask
    offset = np.arctan2(np.mean(np.sin(psi[ok])), np.mean(np.cos(psi[ok])))
    turn = rotations.from_axis_angle(np.array([0.0, 0.0, 1.0]), np.array(offset))
    return rotations.multiply(turn, q_ref)
