"""Start-up time of the commands a student types first.

    python benchmarks/bench_startup.py            # 20 runs of each, a markdown table
    python benchmarks/bench_startup.py --runs 50 --breakdown

Each command runs in a fresh interpreter (subprocess), output to a pipe, so a pager
never starts. ``python -c pass`` is the floor that no command can beat on this machine;
``--breakdown`` lists what ``imukit lesson 1 --plain`` spends its imports on
(``python -X importtime``, cumulative microseconds, top-level packages).
"""

from __future__ import annotations

import argparse
import os
import platform
import resource
import statistics
import subprocess
import sys
import time

from common import cpu_name

COMMANDS = [
    ("python -c pass (the floor)", [sys.executable, "-c", "pass"]),
    ("python -c 'import typer'", [sys.executable, "-c", "import typer"]),
    ("imukit --help", [sys.executable, "-m", "imukit", "--help"]),
    ("imukit --help --lang ru", [sys.executable, "-m", "imukit", "--help", "--lang", "ru"]),
    ("imukit lesson", [sys.executable, "-m", "imukit", "lesson"]),
    (
        "imukit lesson 1 --plain --no-pager",
        [sys.executable, "-m", "imukit", "lesson", "1", "--plain", "--no-pager"],
    ),
    (
        "imukit lesson 1 --no-pager (rich)",
        [sys.executable, "-m", "imukit", "lesson", "1", "--no-pager"],
    ),
    (
        "imukit lesson 1 --no-pager --lang ru",
        [sys.executable, "-m", "imukit", "lesson", "1", "--no-pager", "--lang", "ru"],
    ),
    ("imukit lesson 3 --no-pager", [sys.executable, "-m", "imukit", "lesson", "3", "--no-pager"]),
    ("imukit exercises", [sys.executable, "-m", "imukit", "exercises"]),
]


def time_command(argv: list[str], runs: int) -> tuple[list[float], list[float]]:
    """Wall-clock seconds and CPU seconds (user + system of the child) of each run.

    On a shared machine the wall clock includes waiting for a core; the CPU time does not,
    so it is the steadier figure of what the command itself costs.
    """
    env = dict(os.environ, COLUMNS="100")
    subprocess.run(argv, capture_output=True, env=env, check=True)  # warm the file cache
    wall, cpu = [], []
    for _ in range(runs):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run(argv, capture_output=True, env=env, check=True)
        wall.append(time.perf_counter() - t0)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return wall, cpu


def breakdown(argv: list[str]) -> list[tuple[str, int]]:
    """Cumulative import time (µs) of each top-level import of one run."""
    proc = subprocess.run(
        [sys.executable, "-X", "importtime", *argv[1:]], capture_output=True, text=True
    )
    rows = []
    for line in proc.stderr.splitlines():
        if not line.startswith("import time:") or "|" not in line:
            continue
        _, cumulative, name = line[len("import time:") :].split("|")
        if not cumulative.strip().isdigit():  # the header line
            continue
        if (
            not name.startswith("  ") and name.strip()
        ):  # top level only (no indentation after the bar)
            rows.append((name.strip(), int(cumulative)))
    rows.sort(key=lambda r: -r[1])
    return rows


def machine() -> str:
    cpu = cpu_name()
    try:
        load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    except OSError:
        load = "n/a"
    return (
        f"{platform.system()} {platform.release()}, {cpu}, {os.cpu_count()} cores, "
        f"Python {platform.python_version()}, load average {load}"
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=20)
    parser.add_argument(
        "--breakdown", action="store_true", help="also list import costs of lesson 1"
    )
    args = parser.parse_args(argv)

    print(f"Machine: {machine()}\n")
    print("| Command | wall min s | wall median s | CPU median s | runs |\n|---|---|---|---|---|")
    for label, cmd in COMMANDS:
        wall, cpu = time_command(cmd, args.runs)
        print(
            f"| `{label}` | {min(wall):.3f} | {statistics.median(wall):.3f} "
            f"| {statistics.median(cpu):.3f} | {len(wall)} |"
        )
    if args.breakdown:
        print("\nTop-level imports of `imukit lesson 1 --plain --no-pager` (cumulative ms):\n")
        print("| Module | ms |\n|---|---|")
        for name, us in breakdown(COMMANDS[4][1])[:12]:
            print(f"| {name} | {us / 1000:.1f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
