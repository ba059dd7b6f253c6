"""Benchmark: grade a synthetic class of 30 workspaces (18 exercises each) with `imukit grade`.

Some students carry hostile files (endless loops, sys.exit, os._exit, output floods,
8 GB allocations, syntax errors, crashes, stray children), edited tests, forbidden
imports or a missing folder; see imukit.course.dev.synthetic_class.

    python benchmarks/bench_grade.py [--students 30] [--jobs 2] [--solved] [--isolate on|off]

``--solved``: every student solved every exercise, nobody hostile (the issue's figure).
``--isolate off`` grades the same class without namespaces (the judge stays outside).

    python benchmarks/bench_grade.py --share 0,2,6,14,22

``--share`` measures instead what the sandbox's idle rule (sandbox.IDLE_S, IDLE_SHARE) rests
on: a computing call beside N processes that compute too (all at nice 19, so the other
users of a shared machine are slowed less than the measured ones), sampled as G samples it
(every 50 ms, in windows of IDLE_S): the least share of a processor it got, and the least
share of the time it ran or waited to run (what the rule counts), then the same of a call
that sleeps.

Prints a markdown table row; the last result is in benchmarks/grade.md.
"""

from __future__ import annotations

import argparse
import collections
import os
import platform
import shutil
import tempfile
import time
from pathlib import Path


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--students", type=int, default=30)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--solved", action="store_true", help="a fully solved, honest class")
    ap.add_argument("--isolate", choices=("on", "off", "auto"), default="auto")
    ap.add_argument("--share", help="comma-separated counts of competing processes")
    args = ap.parse_args()
    if args.share:
        share([int(n) for n in args.share.split(",")])
        return

    from imukit.course.dev import synthetic_class
    from imukit.course.grading import grade_class

    base = Path(tempfile.mkdtemp(prefix="imukit-bench-grade-"))
    try:
        if args.solved:
            from imukit.course.manifest import list_exercises
            from imukit.course.workspace import init_workspace

            for i in range(args.students):
                ws, _ = init_workspace(base / "class" / f"student{i + 1:02d}")
                for ex in list_exercises():
                    for f in ex.files:
                        shutil.copyfile(ex.solution_dir() / f, ws / ex.id / f)
        else:
            synthetic_class(base / "class", args.students, seed=args.seed)
        kw = {} if args.isolate == "auto" else {"isolate": args.isolate == "on"}
        load0 = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
        t0 = time.perf_counter()
        summary = grade_class(base / "class", base / "results", jobs=args.jobs, **kw)
        wall = time.perf_counter() - t0
        import resource

        ru = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = ru.ru_utime + ru.ru_stime  # every zygote and forked run, waited for by now
        load1 = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
        statuses = collections.Counter(
            r["status"] for row in summary["rows"] for r in row["exercises"].values()
        )
        runs = sum(statuses.values())
        print(
            f"machine: {platform.machine()}, {os.cpu_count()} CPUs, {platform.processor() or platform.platform()}"
        )
        print(
            f"python {platform.python_version()}, load average before/after: {load0:.2f} / {load1:.2f}"
        )
        print(
            "| students | exercises | runs | jobs | isolated | wall (s) | CPU (s) | CPU per run (ms) | statuses | flags |"
        )
        print("|---|---|---|---|---|---|---|---|---|---|")
        st = ", ".join(f"{k} {v}" for k, v in sorted(statuses.items()))
        iso = summary.get("isolated", "n/a")
        print(
            f"| {summary['students']} | {summary['exercises']} | {runs} | {args.jobs} | {iso} | {wall:.1f} | "
            f"{cpu:.1f} | {1000 * cpu / runs:.0f} | {st} | {summary['flagged']} |"
        )
        for row in summary["rows"]:
            for r in row["exercises"].values():
                if args.solved and r["status"] != "passed":
                    print(
                        f"  not passed: {row['student']} {r['exercise']} {r['status']}: {r['messages'][:2]}"
                    )
    finally:
        shutil.rmtree(base, ignore_errors=True)


def share(counts: list[int], cpu_s: float = 1.0) -> None:
    """A call computing ``cpu_s`` CPU seconds beside each count of busy processes: the least
    share of a processor it got in any window of IDLE_S wall seconds, and its wall / CPU."""
    import signal
    import subprocess
    import sys

    from imukit.course.checker import IDLE_S, IDLE_SHARE, IdleWindow
    from imukit.course.sandbox import _cpu_of, run_or_wait

    proc = os.open("/proc", os.O_RDONLY | os.O_DIRECTORY)  # as the worker opens it for G
    os.nice(19 - os.nice(0))
    print(f"machine: {platform.machine()}, {os.cpu_count()} CPUs; load average {os.getloadavg()}")
    print(
        f"| competing | call | wall (s) | wall / CPU | least CPU share in {IDLE_S:g} s "
        f"| least run-or-wait share | idle below |"
    )
    print("|---|---|---|---|---|---|---|")
    hog = "while True: pass"
    for n in counts:
        hogs = [subprocess.Popen([sys.executable, "-c", hog]) for _ in range(n)]
        try:
            time.sleep(0.5)
            for kind in ("computes", "sleeps"):
                pid = os.fork()
                if pid == 0:
                    if kind == "sleeps":
                        time.sleep(2 * IDLE_S)
                    t = time.process_time()
                    while time.process_time() - t < cpu_s:
                        pass
                    os._exit(0)
                t0 = time.monotonic()
                window, least = IdleWindow(t0, 0.0, run_or_wait(pid, proc)), [1.0, 1.0]
                while True:
                    c, a = _cpu_of(pid), run_or_wait(pid, proc)
                    if c is None or a is None or os.waitpid(pid, os.WNOHANG)[0]:
                        break
                    shares = window.add(time.monotonic(), c, a)
                    if shares is not None:
                        least = [min(least[0], shares[0]), min(least[1], shares[1])]
                    time.sleep(0.05)
                wall = time.monotonic() - t0
                print(
                    f"| {n} | {kind} | {wall:.1f} | {wall / cpu_s:.1f} | {least[0]:.2f} "
                    f"| {least[1]:.2f} | {IDLE_SHARE:g} |"
                )
        finally:
            for h in hogs:
                h.send_signal(signal.SIGKILL)
                h.wait()


if __name__ == "__main__":
    main()
