"""imukit's best filter against the vqf package on real recordings no setting was tuned on.

RING's validation trial 1 (five IMUs on a hand-moved chain, optical reference; see
benchmarks/fusion_heldout.md for where it comes from and how it was checked) has no licence, so it
is not in the repository: set IMUKIT_RING to a folder with its imu_rigid.csv and omc.csv.
Measured there (mean over the five segments, total RMSE after the heading offset): 6-axis imukit
vqf 4.61°, vqf online 4.72°; 9-axis 8.80° / 10.36°; inclination 1.67° / 1.65°. The margins are
a tenth of the segments' spread (±1–2°), so imukit must stay level with the package.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import numpy as np
import pytest

FOLDER = Path(os.environ.get("IMUKIT_RING", "") or "/nonexistent")

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(
        not (FOLDER / "imu_rigid.csv").exists(),
        reason="RING's trial is not here: set IMUKIT_RING to a folder with imu_rigid.csv and omc.csv "
        "(benchmarks/fusion_heldout.md says where they come from)",
    ),
]


@pytest.fixture(scope="module")
def scores():
    pytest.importorskip("vqf")
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
    import fusion_heldout

    out, info = fusion_heldout.evaluate([FOLDER])
    return out, info


def _mean(out, axes, f, key="total_rmse_deg"):
    return float(np.mean([e[key] for e in out[(axes, f)].values()]))


def test_one_clock_for_all_five_segments(scores):
    _, info = scores
    lags = [v[0] for v in info.values()]
    assert len(lags) == 5 and max(lags) - min(lags) <= 0.002


@pytest.mark.parametrize(
    "axes, key, margin",
    [("6-axis", "total_rmse_deg", 0.3), ("9-axis", "total_rmse_deg", 0.3), ("6-axis", "inclination_rmse_deg", 0.1)],
)
def test_imukit_vqf_is_level_with_the_package(scores, axes, key, margin):
    out, _ = scores
    assert _mean(out, axes, "imukit vqf", key) <= _mean(out, axes, "vqf online", key) + margin
