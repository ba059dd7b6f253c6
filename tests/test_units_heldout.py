"""The gyro-unit check's bounds (reader.TILT_RATIO) on real recordings they were not set on.

TILT_RATIO was set on 11 files of shared/realdata and tests/data. Here it meets recordings of
other IMUs: RING's five-IMU chain (IMUKIT_RING, as test_fusion_heldout.py) and RepoIMU's T-stick
(IMUKIT_REPOIMU, as test_fusion_repoimu.py); neither is in the repository (no licence). Measured
on 14 (RING's ten segments, 0.86–0.95; the four T-stick trials, 0.22–0.95): each in its own unit
inside 0.06–8, each 12.6–54.7 with its rad/s numbers scaled as °/s read as rad/s would be, and
0.004–0.017 the other way, so each reads as labelled and each mislabelling is named.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from imukit.io.reader import TILT_RATIO, _tilt_ratio


def _ring():
    root = Path(os.environ.get("IMUKIT_RING", "") or "/nonexistent")
    for f in sorted(root.glob("*/imu_rigid.csv")):
        d = np.genfromtxt(f, delimiter=",", skip_header=3)  # 40 Hz, SI; 9 columns per IMU
        for s in range(d.shape[1] // 9):
            acc, gyr = d[:, 9 * s : 9 * s + 3], d[:, 9 * s + 3 : 9 * s + 6]
            ok = np.isfinite(acc).all(axis=1) & np.isfinite(gyr).all(axis=1)
            if ok.sum() > 100:
                yield f"{f.parent.name} seg{s + 1}", np.flatnonzero(ok) / 40.0, acc[ok], gyr[ok]


def _repoimu():
    root = Path(os.environ.get("IMUKIT_REPOIMU", "") or "/nonexistent")
    for f in sorted(root.glob("TStick_*.csv")):
        d = np.genfromtxt(f, delimiter=";", skip_header=2)  # t s; quaternion; acc m/s²; gyr rad/s
        yield f.stem, d[:, 0], d[:, 5:8], d[:, 8:11]


RECORDINGS = list(_ring()) + list(_repoimu())

pytestmark = pytest.mark.skipif(
    not RECORDINGS,
    reason="no held-out recordings: set IMUKIT_RING and/or IMUKIT_REPOIMU "
    "(benchmarks/fusion_heldout.md and test_fusion_repoimu.py say where they come from)",
)


@pytest.mark.parametrize("name, t, acc, gyr", RECORDINGS, ids=[r[0] for r in RECORDINGS])
def test_held_out_recordings_read_as_labelled_and_mislabelled_ones_are_named(name, t, acc, gyr):
    lo, hi = TILT_RATIO
    own = _tilt_ratio(t, acc, gyr)
    assert own is not None and lo <= own <= hi, (name, own)
    as_deg = _tilt_ratio(t, acc, np.degrees(gyr))  # rad/s numbers read as if °/s were rad/s
    as_rad = _tilt_ratio(t, acc, np.radians(gyr))
    assert as_deg > hi and as_rad < lo, (name, as_deg, as_rad)
