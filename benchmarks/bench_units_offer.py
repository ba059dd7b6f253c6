"""What the --units offer costs when it reads on to the gyro's first motion (reader._moves_later).

A foot logger's CSV (t_us, seq, ax, ay, az, gx, gy, gz, valid; g and °/s, no units in the
header, ~55 bytes a row, 200 Hz) in two shapes: still for 30 s then walking to the end, and still
to the end (the worst case: the offer reads the whole file). For each: the CPU time of the
refusal without --units (which now names gyr=deg/s for the walk), and of the whole read with
--units acc=g,gyr=deg/s that follows it. Files are written to --dir, never committed.

    python benchmarks/bench_units_offer.py [--rows 1700000] [--dir /tmp]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from imukit.errors import DataFormatError  # noqa: E402
from imukit.io.reader import load  # noqa: E402


def write(path: Path, rows: int, still: int) -> Path:
    rng = np.random.default_rng(1)
    k = np.arange(rows)
    swing = np.where(k >= still, np.sin(2 * np.pi * k / 200) ** 8, 0.0)  # a step a second
    acc = np.c_[0.02 + 0 * k, -0.01 + 0 * k, 1 + 1.5 * swing] + rng.normal(0, 0.003, (rows, 3))
    gyr = np.c_[0.4 + 0 * k, 690 * swing, -0.3 + 0 * k] + rng.normal(0, 0.1, (rows, 3))
    with open(path, "w") as f:
        f.write("t_us, seq, ax, ay, az, gx, gy, gz, valid\n")
        np.savetxt(f, np.c_[1e6 + 5000 * k, k, acc, gyr, np.ones(rows)], delimiter=",",
                   fmt=["%d", "%d"] + ["%.4f"] * 6 + ["%d"])  # fmt: skip
    return path


def cpu(fn) -> tuple[float, str]:
    c0 = time.process_time()
    try:
        fn()
        said = ""
    except DataFormatError as exc:
        said = str(exc).split("e.g. ")[1].split(" (")[0]
    return time.process_time() - c0, said


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--rows", type=int, default=1_700_000)
    ap.add_argument("--dir", default="/tmp")
    a = ap.parse_args()
    print("| file | MB | refusal, CPU s | offer | read with --units, CPU s | refusal / read |")
    print("|---|---|---|---|---|---|")
    for name, still in (("still 30 s, then walking", 6000), ("still to the end", a.rows)):
        path = write(Path(a.dir) / f"imukit_units_offer_{still}.csv", a.rows, still)
        refuse, said = cpu(lambda p=path: load(p, progress=False))
        read, _ = cpu(lambda p=path: load(p, progress=False, units="acc=g,gyr=deg/s"))
        mb = path.stat().st_size / 1e6
        print(f"| {name} | {mb:.0f} | {refuse:.2f} | {said} | {read:.2f} | {refuse / read:.2f} |")
        path.unlink()


if __name__ == "__main__":
    main()
