"""Reading a large recording: peak memory and time of imukit.io.reader.load against np.loadtxt and NPZ.

The file: 1 hour at 1 kHz, 12 columns (t, acc, gyr, mag, pressure, temp) as the imukit CSV,
~400 MB, written to /tmp (never committed), plus the same data as .npz. Each reader runs in a
fresh process, so its peak RSS (VmHWM in /proc/self/status) is its own; the baseline is a
process that imports numpy and imukit and reads nothing.

    python benchmarks/bench_io.py [--rows 3600000] [--dir /tmp] [--repeat 2]

Prints a Markdown table for benchmarks/README.md: seconds (best of --repeat), peak RSS, and
(peak − baseline) / (size of the final float64 arrays).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

from common import cpu_name, load_average

COLUMNS = 12

PROBE = r"""
import json, sys, time
import numpy as np
import imukit.io, imukit.io.reader, imukit.recording
kind, path = sys.argv[1], sys.argv[2]
t0, c0 = time.perf_counter(), time.process_time()
if kind == "baseline":
    n = 0
elif kind == "loadtxt":
    a = np.loadtxt(path, delimiter=",", comments="#", skiprows=3)
    n = a.size
elif kind in ("imukit_csv", "imukit_npz"):
    r = imukit.io.reader.load(path, progress=False)
    n = sum(getattr(r, c).size for c in r.channels) + r.t.size
dt, cpu = time.perf_counter() - t0, time.process_time() - c0
# VmHWM: this process's own peak (ru_maxrss would keep the parent's peak across exec)
hwm = next(int(l.split()[1]) for l in open("/proc/self/status") if l.startswith("VmHWM"))
print(json.dumps({"s": dt, "cpu": cpu, "rss_mb": hwm / 1024, "values": n}))
"""


def make_files(folder: Path, rows: int) -> tuple[Path, Path]:
    """Write the CSV (in blocks, so the writer needs little memory) and the NPZ."""
    import numpy as np

    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    from imukit.io.reader import load
    from imukit.recording import header_text

    csv = folder / f"imukit_bench_{rows}.csv"
    npz = folder / f"imukit_bench_{rows}.npz"
    if csv.exists() and npz.exists():
        return csv, npz
    rng = np.random.default_rng(0)
    cols = ["t"] + [f"{c}_{a}" for c in ("acc", "gyr", "mag") for a in "xyz"] + ["pressure", "temp"]
    meta = {"sample_rate_hz": 1000.0, "source": "bench_io"}
    block = 200_000
    with open(csv, "w", encoding="utf-8") as fh:
        fh.write(header_text(cols, meta))
        for start in range(0, rows, block):
            n = min(block, rows - start)
            t = (start + np.arange(n)) / 1000.0
            data = np.column_stack(
                [
                    t,
                    rng.normal([0, 0, 9.81], 0.02, (n, 3)),
                    rng.normal(0, 0.003, (n, 3)),
                    rng.normal([20, 0, -40], 0.3, (n, 3)),
                    rng.normal(101325, 2.0, n),
                    rng.normal(24.5, 0.05, n),
                ]
            )
            np.savetxt(fh, data, fmt="%.10g", delimiter=",")
    rec = load(csv)
    rec.meta.pop("read", None)
    rec.save(npz)
    return csv, npz


def probe(kind: str, path: Path) -> dict:
    out = subprocess.run(
        [sys.executable, "-c", PROBE, kind, str(path)],
        capture_output=True,
        text=True,
        check=True,
        cwd=Path(__file__).resolve().parents[1],
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def machine() -> str:
    import numpy

    return (
        f"{cpu_name()}, {os.cpu_count()} cores, Python {platform.python_version()}, numpy {numpy.__version__}, "
        f"load average {load_average():.1f} at the start"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rows", type=int, default=3_600_000)
    ap.add_argument("--dir", type=Path, default=Path("/tmp"))
    ap.add_argument("--repeat", type=int, default=2)
    args = ap.parse_args()
    t0 = time.perf_counter()
    csv, npz = make_files(args.dir, args.rows)
    print(
        f"files ready in {time.perf_counter() - t0:.0f} s: {csv} ({csv.stat().st_size / 1e6:.0f} MB), "
        f"{npz} ({npz.stat().st_size / 1e6:.0f} MB)",
        file=sys.stderr,
    )
    final_mb = args.rows * COLUMNS * 8 / 2**20
    base = min((probe("baseline", csv) for _ in range(2)), key=lambda r: r["rss_mb"])
    rows = []
    for kind, path in (("loadtxt", csv), ("imukit_csv", csv), ("imukit_npz", npz)):
        runs = [probe(kind, path) for _ in range(args.repeat)]
        best = min(r["s"] for r in runs)
        cpu = min(r["cpu"] for r in runs)
        rss = max(r["rss_mb"] for r in runs)
        rows.append((kind, best, cpu, rss, (rss - base["rss_mb"]) / final_mb))
        print(f"{kind}: {best:.1f} s wall, {cpu:.1f} s CPU, {rss:.0f} MB", file=sys.stderr)
    loadtxt_s, loadtxt_cpu = rows[0][1], rows[0][2]
    print(f"Machine: {machine()}\n")
    print(
        f"File: {args.rows} rows × {COLUMNS} columns, CSV {csv.stat().st_size / 1e6:.0f} MB, "
        f"NPZ {npz.stat().st_size / 1e6:.0f} MB; final float64 arrays {final_mb:.0f} MiB; "
        f"baseline process (numpy + imukit imported) {base['rss_mb']:.0f} MiB.\n"
    )
    print(
        f"| reader | wall, s (best of {args.repeat}) | CPU, s | CPU × np.loadtxt | peak RSS, MiB "
        "| (peak − baseline) / arrays |"
    )
    print("|---|---|---|---|---|---|")
    names = {
        "loadtxt": "`np.loadtxt` (whole file)",
        "imukit_csv": "`imukit.io.reader.load` CSV",
        "imukit_npz": "`imukit.io.reader.load` NPZ",
    }
    for kind, s, cpu, rss, ratio in rows:
        print(
            f"| {names[kind]} | {s:.1f} | {cpu:.1f} | {cpu / loadtxt_cpu:.2f} | {rss:.0f} | {ratio:.2f} |"
        )
    del loadtxt_s


if __name__ == "__main__":
    main()
