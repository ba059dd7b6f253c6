"""Benchmark: grade a synthetic class of 30 workspaces (18 exercises each) with `imukit grade`.

Some students carry hostile files (endless loops, sys.exit, os._exit, output floods,
8 GB allocations, syntax errors, crashes, stray children), edited tests, forbidden
imports or a missing folder; see imukit.course.dev.synthetic_class.

    python benchmarks/bench_grade.py [--students 30] [--jobs 2] [--solved] [--isolate on|off]

``--solved``: every student solved every exercise, nobody hostile (the issue's figure).
``--isolate off`` grades the same class without namespaces (the judge stays outside).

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
    args = ap.parse_args()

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


if __name__ == "__main__":
    main()
