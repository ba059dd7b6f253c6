"""Set-up and agreement: a missing pytest is named, not blamed on the student; the per-test
limit is CPU time (a busy machine does not fail a correct exercise); results are data."""

from __future__ import annotations

import sys

import numpy as np
import pytest
from conftest import plain_pytest
from conftest import solve as _solve  # the workspace fixture ws is there too

from imukit.course import wire
from imukit.course.manifest import get_exercise


def test_check_without_pytest_says_so_in_one_line(ws, run_cli, monkeypatch):
    _solve(ws, "01")
    monkeypatch.setitem(sys.modules, "pytest", None)  # import pytest now fails
    code, out, err = run_cli("check", "01")
    assert code == 1
    assert "pytest is missing or broken" in err and "pip install pytest" in err
    assert "sys.exit" not in out + err and "Traceback" not in err


def test_grade_without_pytest_says_so_in_one_line(ws, run_cli, monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "pytest", None)
    code, _, err = run_cli("grade", str(ws), "--out", str(tmp_path / "res"), "--only", "01")
    assert code == 1 and "pytest is missing or broken" in err
    assert not (tmp_path / "res" / "grades.csv").exists()


def test_an_output_that_cannot_be_a_folder_is_refused_before_grading(ws, run_cli, tmp_path):
    # once the class was graded first (every exercise, tens of seconds) and then refused
    # with a bare "File exists"
    taken = tmp_path / "grades.txt"
    taken.write_text("an instructor's notes\n")
    for lang, says in (
        ("en", "--out grades.txt is a file, not a folder: give a folder for the results"),
        ("ru", "--out grades.txt — файл, а не папка: укажите папку для итогов"),
    ):
        code, out, err = run_cli("grade", str(ws), "--out", str(taken), "--lang", lang)
        assert code == 1 and says in err, err
        assert err.count("\n") == 1 and "Traceback" not in err
        assert "grading" not in out and "оценка" not in out  # nothing was graded
    assert taken.read_text() == "an instructor's notes\n"


@pytest.mark.slow
def test_waiting_is_not_computing_plain_pytest_and_check_agree(ws, run_cli):
    # 3 s of sleep in one call: waiting, not computing. At home (check, plain pytest) it is
    # ended after IDLE_S as grading ends it; 1 s of sleep, under IDLE_S, passes in both.
    ex = _solve(ws, "01")
    f = ws / ex.id / "altitude.py"
    solved = f.read_text()
    doc = '    """Pressure in hectopascals -> pascals."""'
    for sleep, passes in ((1.0, True), (3.0, False)):
        f.write_text(solved.replace(doc, f"{doc}\n    import time\n\n    time.sleep({sleep})"))
        code, out, _ = run_cli("check", "01")
        assert (code == 0) == passes, out
        run = plain_pytest(ws, ex.id)
        assert (run.returncode == 0) == passes, run.stdout[-2000:]
        if not passes:
            assert "waited 2 s without computing" in " ".join(out.split()), out
            assert "waited 2 s without computing" in run.stdout, run.stdout[-2000:]


def test_values_cross_as_plain_data_and_nothing_else():
    from collections import namedtuple

    P = namedtuple("P", "x y")
    value = {
        "a": np.arange(6.0).reshape(2, 3),
        "t": (1, 2.5, "s", None, True),
        "n": P(1.0, np.float32(2.0)),
        "c": 1 + 2j,
        "nan": float("nan"),
    }
    back = wire.decode(wire.encode(value))
    assert back["a"].shape == (2, 3) and back["t"] == (1, 2.5, "s", None, True)
    assert back["n"].y == np.float32(2.0) and back["c"] == 1 + 2j and np.isnan(back["nan"])
    # code never crosses: a function, a generator or an object array arrive as their type
    odd = wire.decode(wire.encode([len, (i for i in ()), np.array([object()])]))
    assert all(isinstance(o, wire.Opaque) for o in odd)
    # a message claiming an object dtype is refused, not unpickled
    forged = wire.encode(np.zeros(2)).replace(b"<f8", b"|O8")
    with pytest.raises(wire.WireError):
        wire.decode(forged)


def test_a_result_too_big_for_the_judge_is_refused_not_built(monkeypatch):
    import struct

    # ~17 MB of "[]," would be millions of lists in the judge: refused before json reads it
    body = b"[" + b"[]," * (6 * 2**20) + b"[]]"
    forged = struct.pack(">Q", len(body)) + body + struct.pack(">I", 0)
    with pytest.raises(wire.WireError, match="more than a result may be"):
        wire.decode(forged)
    big = np.zeros(4 * 2**20)  # 32 MB of numbers is fine: they cross as raw bytes
    assert wire.decode(wire.encode(big)).shape == big.shape
    # the student's side refuses such a structure too, shown here against a 64 KB limit for
    # the header (building and refusing 6 M lists against the real one took 15 s)
    monkeypatch.setattr(wire, "MAX_HEADER", 2**16)
    with pytest.raises(wire.WireError, match="more than a result may be"):
        wire.encode([[]] * 2**15)  # 96 KB of "[],"
    assert wire.decode(wire.encode([[]] * 2**13)) == [[]] * 2**13  # 24 KB: crosses


def test_an_expected_exception_crosses_as_type_and_message():
    data = wire.exception_data(ValueError("a face is missing"), "six_recording.py, line 40")
    with pytest.raises(ValueError, match="a face is missing") as e:
        wire.raise_remote(data)
    assert e.value.student_where == "six_recording.py, line 40"
    # SystemExit from the student's code is an ordinary failure in the judge, not an exit
    with pytest.raises(wire.StudentError):
        wire.raise_remote(wire.exception_data(SystemExit(3)))


@pytest.mark.slow
def test_a_killed_worker_costs_one_exercise_and_is_started_again(tmp_path):
    from imukit.course.grading import prepare_tests
    from imukit.course.worker import Worker

    ex = get_exercise("01")
    tests = prepare_tests([ex], tmp_path / "tests", None)
    w = Worker(0, tests, isolate=sys.platform.startswith("linux"), hide=[])
    try:
        assert w.run(ex, ex.solution_dir(), ex.timeout_s, ex.memory_mb).ok
        w.sandbox[0].kill()
        w.sandbox[0].wait()
        lost = w.run(ex, ex.solution_dir(), ex.timeout_s, ex.memory_mb)
        again = w.run(ex, ex.solution_dir(), ex.timeout_s, ex.memory_mb)
        assert again.ok and lost.status in ("passed", "error", "crashed")
        w.judge[0].kill()
        w.judge[0].wait()
        assert w.run(ex, ex.solution_dir(), ex.timeout_s, ex.memory_mb).ok
    finally:
        w.close()
