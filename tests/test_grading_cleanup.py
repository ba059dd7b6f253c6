"""The grader's temporary folders go away however the grader ends.

A grader stopped politely (SIGTERM: a CI job cancelled, ``timeout``) removes its workers'
folders before it exits; one killed outright (SIGKILL) cannot, and the next grader removes
them, while a folder whose grader still runs is left alone.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest
from conftest import hung_hpa_to_pa, solve

from imukit.course.workspace import init_workspace

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(not sys.platform.startswith("linux"), reason="flock and signals"),
]


def _class(root: Path) -> Path:
    """Eight students whose exercise 01 waits (2 s a call: a grader of them runs for 20 s or
    more, however long the test's own grading, of the next student, takes)."""
    for name in ("ann", "bob", "cat", "dan", "eve", "fay", "gus", "hal"):
        ws, _ = init_workspace(root / name)
        ex = solve(ws, "01")
        f = ws / ex.id / "altitude.py"
        f.write_text(f.read_text() + hung_hpa_to_pa("    _time.sleep(1000)\n"))
    return root


def _grader(subs: Path, out: Path, tmp: Path) -> subprocess.Popen:
    """``imukit grade`` in a process of its own, its temporary folders in ``tmp``."""
    env = dict(os.environ, TMPDIR=str(tmp), PYTHONPATH=os.pathsep.join(sys.path))
    return subprocess.Popen(
        [sys.executable, "-m", "imukit", "grade", str(subs), "-o", str(out), "-j", "2"]
        + ["--only", "01"],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )


def _folders(tmp: Path) -> list[str]:
    return sorted(p.name for p in tmp.glob("imukit-*"))


def _started(proc: subprocess.Popen, tmp: Path, known=(), in_flight=False) -> list[str]:
    """Wait until the grader's two workers are there (their folders, not in ``known``, made
    to the end) and, ``in_flight``, each grades an exercise (its files staged, ``stage/jN``);
    returns its folders."""
    end = time.monotonic() + 120
    while time.monotonic() < end and proc.poll() is None:
        new = [n for n in _folders(tmp) if n not in known]
        workers = [n for n in new if n.startswith("imukit-w")]
        if len(workers) == 2 and all(
            (tmp / n / "home").exists() and (not in_flight or any((tmp / n / "stage").glob("j*")))
            for n in workers
        ):
            return new
        time.sleep(0.1)
    pytest.fail(f"the grader did not start its workers: {proc.poll()}, {_folders(tmp)}")


def test_a_grader_stopped_with_sigterm_removes_its_folders(tmp_path):
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    proc = _grader(_class(tmp_path / "subs"), tmp_path / "out", tmp)
    try:
        assert len(_started(proc, tmp, in_flight=True)) == 3  # two workers' and the class's
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
        proc.wait()
    assert proc.returncode == 130, err  # as after Ctrl-C
    assert err.decode().strip().endswith("imukit: error: interrupted"), err  # said, not silent
    assert _folders(tmp) == [], (
        err.decode()[-3000:],
        [sorted(os.listdir(tmp / n)) for n in _folders(tmp)],
    )


def test_a_killed_graders_folders_are_removed_by_the_next_one_and_a_running_ones_kept(
    tmp_path, monkeypatch
):
    from imukit.course.grading import grade_class

    tmp = tmp_path / "tmp"
    tmp.mkdir()
    subs = _class(tmp_path / "subs")
    killed = _grader(subs, tmp_path / "out1", tmp)
    try:
        left = _started(killed, tmp)
    finally:
        killed.kill()
        killed.wait()
    assert _folders(tmp) == left  # what a killed grader leaves
    running = _grader(subs, tmp_path / "out2", tmp)
    try:
        theirs = _started(running, tmp, known=left)
        # the next grader, in this process, grades one honest student
        monkeypatch.setattr(tempfile, "tempdir", str(tmp))
        ws, _ = init_workspace(tmp_path / "next" / "cleo")
        solve(ws, "01")
        summary = grade_class(tmp_path / "next", tmp_path / "out3", jobs=2, only="01")
        assert summary["rows"][0]["total"] == 1
        assert _folders(tmp) == theirs  # the killed one's gone, the running one's kept
    finally:
        running.kill()
        running.wait()
