"""The fusion filters on real recordings without ground truth: stability, rest and agreement.

    nice -n 10 python benchmarks/fusion_other_real.py    # prints a markdown table

../shared/realdata/vqf_testdata (285.7 Hz, 47 s, rest-motion-rest; MIT) and xio_fusion
(x-io's example, ~100 Hz, 135 s, hand-moved; MIT). No truth: what can be checked is that
every filter stays finite, finds the rests, agrees with the others (and with the vqf
package) during the motion, and comes back to the accelerometer's level at the final rest.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from imukit import rotations
from imukit.fusion import run
from imukit.recording import Recording

NAMES = ("complementary", "mahony", "madgwick", "vqf")


def realdata() -> Path:
    env = os.environ.get("IMUKIT_REALDATA")
    return Path(env) if env else Path(__file__).resolve().parents[2] / "shared" / "realdata"


def load_vqf(root):
    d = np.genfromtxt(root / "vqf_testdata" / "imu_data.csv.gz", delimiter=",", names=True)
    tri = {
        p: np.column_stack([d[f"{p}_{a}_{u}"] for a in "xyz"])
        for p, u in (("gyr", "rad_s"), ("acc", "m_s2"), ("mag", "uT"))
    }
    return Recording(d["t_s"], **tri, meta={"sample_rate_hz": 285.7142857142857})


def load_xio(root):
    d = np.loadtxt(root / "xio_fusion" / "sensor_data.csv", delimiter=",", skiprows=1)
    return Recording(d[:, 0], gyr=np.radians(d[:, 1:4]), acc=d[:, 4:7] * 9.80665, mag=d[:, 7:10])


def main() -> None:
    root = realdata()
    print(
        "| recording | filter | at rest, % | bias, °/s | angle to the other filters (median over them) in motion: median / p95, ° | end: off the acc level, ° |"
    )
    print("|---|---|---:|---|---:|---:|")
    for label, rec in (("vqf_testdata", load_vqf(root)), ("xio_fusion", load_xio(root))):
        outs = {n: run(rec, n) for n in NAMES}
        a_end = rec.acc[-50:].mean(axis=0)
        a_end /= np.linalg.norm(a_end)
        for n, o in outs.items():
            others = [outs[k].q for k in NAMES if k != n]
            d = np.median([np.degrees(rotations.angle_between(o.q, q)) for q in others], axis=0)
            moving = (o.flags & 16) == 0
            up = rotations.rotate_inverse(o.q[-1], np.array([0.0, 0.0, 1.0]))
            end = np.degrees(np.arccos(np.clip(up @ a_end, -1, 1)))
            assert np.all(np.isfinite(o.q))
            b = ", ".join(f"{x:+.2f}" for x in np.degrees(o.bias))
            print(
                f"| {label} | {n} | {100 * (1 - moving.mean()):.0f} | {b} | {np.median(d[moving]):.2f} / {np.percentile(d[moving], 95):.2f} | {end:.2f} |"
            )


if __name__ == "__main__":
    main()
