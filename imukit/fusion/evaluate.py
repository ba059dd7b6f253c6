"""Accuracy against optical ground truth, the way BROAD computes it.

Laidig, Caruso, Cereatti, Seel, "BROAD — A Benchmark for Robust Inertial Orientation
Estimation", Data 6(7), 2021 (github.com/dlaidig/broad, example_code/broad_utils.py):
the error quaternion in the earth frame is q_err = q_imu ⊗ q_ref*; the total error is
its rotation angle, the heading error 2·atan(|z/w|), the inclination error
2·acos(√(w² + z²)); each RMSE is taken over the samples of the movement phase only.
The dataset's reference is already expressed in ENU (the authors aligned the optical
frame), so no heading offset is removed, as in BROAD's own evaluation.
"""

from __future__ import annotations

import dataclasses
import gzip
from pathlib import Path

import numpy as np

from imukit import rotations
from imukit.errors import DataFormatError
from imukit.fusion.run import run
from imukit.io.columns import REFERENCE_COLUMNS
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
    """Read a BROAD trial CSV (see realdata/broad/SOURCE.txt for the columns)."""
    path = Path(path)
    try:
        opener = gzip.open if path.suffix == ".gz" else open
        with opener(path, "rt") as fh:
            names = fh.readline().strip().split(",")
            table = np.loadtxt(fh, delimiter=",", ndmin=2)
    except (OSError, ValueError, EOFError, UnicodeDecodeError) as exc:
        raise DataFormatError(
            f"not a BROAD trial CSV ({exc})",
            path=path,
            ru=f"это не CSV-файл опыта BROAD ({exc})",
        ) from None
    need = ("t_s", "gyr_x_rad_s", "acc_x_m_s2", "mag_x_uT", "opt_qw", "movement")
    if table.shape[1] != len(names) or any(n not in names for n in need):
        raise DataFormatError(
            "not a BROAD trial CSV: missing columns t_s, gyr_*, acc_*, mag_*, opt_*, movement",
            path=path,
            ru="это не CSV-файл опыта BROAD: нет столбцов t_s, gyr_*, acc_*, mag_*, opt_*, movement",
        )
    d = {n: table[:, k] for k, n in enumerate(names)}

    def triad(prefix, unit):
        return np.column_stack([d[f"{prefix}_{a}_{unit}"] for a in "xyz"])

    rec = Recording(
        d["t_s"],
        gyr=triad("gyr", "rad_s"),
        acc=triad("acc", "m_s2"),
        mag=triad("mag", "uT"),
        meta={"sample_rate_hz": BROAD_RATE_HZ, "source": f"broad:{path.name}"},
    )
    q_ref = np.column_stack([d[c] for c in ("opt_qw", "opt_qx", "opt_qy", "opt_qz")])
    name = path.name.split(".")[0]
    return BroadTrial(name, rec, q_ref, d["movement"].astype(bool))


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
    """Whether the file a recording was read from carries an optical reference in BROAD's
    columns (opt_q*, movement): the reader lists them among the columns it did not use."""
    ignored = set((rec.meta.get("read") or {}).get("ignored_columns") or ())
    return set(REFERENCE_COLUMNS) <= ignored


def file_reference(t, path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """The optical reference of the file at ``path`` at the times ``t`` (N,) s: (q_ref (N, 4),
    movement (N,) bool), matched by time stamp (the fused part may be one segment of the file,
    or a calibrated copy); NaN and False where the file has no such stamp."""
    trial = load_broad_trial(path)
    ref_t = trial.rec.t
    t = np.asarray(t, dtype=float)
    k = np.clip(np.searchsorted(ref_t, t), 0, len(ref_t) - 1)
    same = np.abs(ref_t[k] - t) <= 1e-6
    q = np.where(same[:, None], trial.q_ref[k], np.nan)
    return q, same & trial.movement[k]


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
