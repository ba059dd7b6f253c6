"""What every benchmark script needs: the machine's name and load, and a CPU-time best-of.

The scripts run as ``python benchmarks/bench_x.py``, so this folder is on ``sys.path`` and
``from common import ...`` finds this file.
"""

from __future__ import annotations

import os
import platform
import time


def cpu_name() -> str:
    """The processor's model name (/proc/cpuinfo), else what platform knows."""
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def load_average() -> float:
    """The 1-minute load average (NaN where the system has none): on a shared machine it says
    how much of a wall-clock figure was waiting for a core."""
    return os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")


def best_cpu(fn, repeat: int) -> float:
    """The least CPU time (process_time, s) of ``repeat`` calls of ``fn``: other jobs on the
    machine lengthen the wall clock, not this process's CPU time."""
    times = []
    for _ in range(repeat):
        t0 = time.process_time()
        fn()
        times.append(time.process_time() - t0)
    return min(times)
