"""imukit's VQF (implemented from the paper) against the authors' package on the same data.

Optional: needs ``pip install vqf`` (the recording is tests/data/vqf_testdata). Same settings as the package's
defaults (τ_acc 3 s, τ_mag 9 s; rest_gain=1: imukit's faster correction at rest is off), the VQF test recording
(285.7 Hz, 47 s, rest - motion - rest). Measured: orientation within 0.16° on average and
0.52° at most of the package's after the first 10 s, the same gyro bias to 0.001 °/s and
the same rest samples (99.99 %). Tolerances: about twice those.
"""

from __future__ import annotations

import numpy as np
import pytest

from imukit import rotations
from imukit.fusion import run
from imukit.recording import Recording

vqf = pytest.importorskip("vqf")
RATE = 285.7142857142857


@pytest.fixture(scope="module")
def testdata(refdata):
    d = np.genfromtxt(refdata / "vqf_testdata" / "imu_data.csv.gz", delimiter=",", names=True)

    def tri(p, unit):
        return np.column_stack([d[f"{p}_{a}_{unit}"] for a in "xyz"])

    return Recording(
        d["t_s"],
        gyr=tri("gyr", "rad_s"),
        acc=tri("acc", "m_s2"),
        mag=tri("mag", "uT"),
        meta={"sample_rate_hz": RATE},
    )


@pytest.mark.slow
def test_orientation_bias_and_rest_match_the_vqf_package(testdata):
    rec = testdata
    g, a, m = (np.ascontiguousarray(x) for x in (rec.gyr, rec.acc, rec.mag))
    ref = vqf.VQF(1.0 / RATE).updateBatch(g, a, m)
    o = run(rec, "vqf", rest_gain=1.0, tau_acc_s=3.0, tau_mag_s=9.0)
    diff = np.degrees(rotations.angle_between(o.q, ref["quat9D"]))[int(10 * RATE) :]
    assert diff.mean() < 0.3 and diff.max() < 1.0, (diff.mean(), diff.max())
    assert np.abs(o.bias - ref["bias"][-1]).max() < np.radians(0.005)
    rest = (o.flags & 16) != 0
    assert (rest == ref["restDetected"].astype(bool)).mean() > 0.999
    # the upstream test's structure: at rest at 500-2000 and 13000-end, moving 3000-11000
    assert rest[500:2000].all() and rest[13000:].all() and not rest[3000:11000].any()
