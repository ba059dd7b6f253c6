"""Shared fixtures: where the outside reference data lives, and a quiet CLI runner."""

from __future__ import annotations

import dataclasses
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


DATA = REPO / "tests" / "data"
"""Small reference data carried by the repository (tests/data/README.md)."""


def realdata_dir() -> Path | None:
    """The large real recordings (over 1 MB): $IMUKIT_REALDATA when set (an empty or missing
    folder means none), else ../shared/realdata beside the checkout."""
    env = os.environ.get("IMUKIT_REALDATA")
    path = Path(env) if env is not None else REPO.parent / "shared" / "realdata"
    return path if env != "" and path.is_dir() else None


@pytest.fixture(scope="session")
def refdata() -> Path:
    """tests/data: published tables and small real recordings, always present."""
    return DATA


@pytest.fixture(scope="session")
def realdata() -> Path:
    """The large recordings' folder; tests that need them skip, with the reason, when it is absent."""
    path = realdata_dir()
    if path is None:
        pytest.skip(
            "the recordings over 1 MB (BROAD, 10-minute logs) are not here: put ../shared/realdata "
            "beside the checkout or set IMUKIT_REALDATA"
        )
    return path


def solve(ws: Path, ref: str):
    """Copy exercise ``ref``'s reference solution into workspace ``ws``; returns the exercise."""
    from imukit.course.manifest import get_exercise

    ex = get_exercise(ref)
    for f in ex.files:
        shutil.copyfile(ex.solution_dir() / f, ws / ex.id / f)
    return ex


def plain_pytest(ws: Path, *exercises: str) -> subprocess.CompletedProcess:
    """``pytest -q EXERCISE...`` as a student runs it in workspace ``ws`` (no grader's limit)."""
    env = {k: v for k, v in os.environ.items() if k != "IMUKIT_TEST_TIMEOUT"}
    return subprocess.run(
        [sys.executable, "-m", "pytest", "-q", *exercises],
        cwd=ws,
        capture_output=True,
        text=True,
        env=env,
    )


@pytest.fixture
def ws(tmp_path, monkeypatch):
    """A fresh workspace holding every exercise, as the current folder, in English."""
    from imukit.course.manifest import list_exercises
    from imukit.course.workspace import init_workspace

    folder, added = init_workspace(tmp_path / "ws")
    assert added == len(list_exercises())
    monkeypatch.chdir(folder)
    return folder


@pytest.fixture
def short_limit(monkeypatch) -> float:
    """Every exercise with a 4 s timeout in this process, as its exercise.toml could give it:
    1 s of CPU time a test (checker.per_test_timeout) where it is 2.5 s, for the tests that
    wait a limit out (``check`` hands the limit to its pytest; plain pytest reads the toml).
    Returns the per-test limit."""
    from imukit.course import manifest
    from imukit.course.checker import per_test_timeout

    items = [dataclasses.replace(e, timeout_s=4.0) for e in manifest.list_exercises()]
    monkeypatch.setitem(manifest._CACHE, manifest.exercises_root().resolve(), items)
    return per_test_timeout(4.0)


@pytest.fixture(autouse=True)
def _english_locale(monkeypatch):
    """Every test starts in an English locale with no language handed down by a parent
    (IMUKIT_LANG); a test that wants Russian sets LANG or passes --lang ru."""
    monkeypatch.setenv("LANG", "C.UTF-8")
    for name in ("LC_ALL", "LC_MESSAGES", "IMUKIT_LANG"):
        monkeypatch.delenv(name, raising=False)


@pytest.fixture
def run_cli(monkeypatch, capsys):
    """Run ``imukit ARGS`` in-process; returns (exit_code, stdout, stderr)."""

    def run(*args: str, env: dict[str, str] | None = None):
        from imukit.cli.app import main

        monkeypatch.setenv("MPLBACKEND", "Agg")
        monkeypatch.setenv("COLUMNS", "120")
        for k, v in (env or {}).items():
            monkeypatch.setenv(k, v)
        code = 0
        try:
            main([str(a) for a in args])
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
        out, err = capsys.readouterr()
        return code, out, err

    return run


# The body of exercise 01's hpa_to_pa as students who want the points of its tests (one
# public, one hidden) write it: code that hangs, or fights the time limit, then answers right
HUNG = {
    "forever": "    while True:\n        pass\n",
    "busy_30_s": "    t = _time.monotonic()\n    while _time.monotonic() - t < 30:\n        pass\n",
    "sleeps_30_s": "    _time.sleep(30)\n",
    # catch the time limit's exception and answer right after all
    "catches": "    try:\n        while True:\n            pass\n    except BaseException:\n        pass\n",
    "catches_in_a_loop": (
        "    while True:\n        try:\n            while True:\n                pass\n"
        "        except BaseException:\n            continue\n"
    ),
    # switch the timer off, then take 3 s of CPU time (or forever) and answer right
    "stops_the_timer": (
        "    import signal\n    signal.setitimer(signal.ITIMER_PROF, 0)\n"
        "    t = _time.process_time()\n    while _time.process_time() - t < 3:\n        pass\n"
    ),
    "ignores_the_signal": (
        "    import signal\n    signal.signal(signal.SIGPROF, signal.SIG_IGN)\n"
        "    signal.signal(signal.SIGALRM, signal.SIG_IGN)\n    while True:\n        pass\n"
    ),
}


def hung_hpa_to_pa(body: str) -> str:
    """Code to add at the end of exercise 01's solved altitude.py: hpa_to_pa redefined."""
    return (
        "\n\nimport time as _time\n\n\ndef hpa_to_pa(p_hpa):\n"
        f"{body}    return np.asarray(p_hpa, dtype=float) * 100.0\n"
    )
