"""Guards for the grader: what a submission may bring in (no symlinks to files outside it),
where its code may write (a throwaway HOME, not the grader's), that reaching into the grader
is flagged in the grade, and that a test erroring in its setup counts as not passed."""

from __future__ import annotations

import shutil

import pytest

from imukit.course.grading import grade_class
from imukit.course.manifest import get_exercise
from imukit.course.results import summarise
from imukit.course.worker import stage_files
from imukit.course.workspace import init_workspace

LEAK = "\nimport os\n\nwith open(os.path.expanduser('~/leak.txt'), 'w') as _f:\n    _f.write('x')\n"
TAMPER = "\nimport imukit.course.pytest_plugin as _p  # noqa: F401\n"


def test_a_symlinked_submission_file_is_not_taken(tmp_path):
    ex = get_exercise("01")
    ws, _ = init_workspace(tmp_path / "ws")
    name = ex.files[0]
    target = ws / ex.id / name
    target.unlink()
    # a link to the course's own solution (or any file of the grader's machine)
    target.symlink_to(ex.solution_dir() / name)
    d = tmp_path / "run"
    stage_files(ex, ws / ex.id, d)
    assert not (d / name).exists()
    # a regular file is taken as it is
    target.unlink()
    shutil.copyfile(ex.solution_dir() / name, target)
    d = tmp_path / "run2"
    stage_files(ex, ws / ex.id, d)
    assert (d / name).read_bytes() == target.read_bytes()


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    root = tmp_path_factory.mktemp("guard-class")
    home = root / "grader-home"
    home.mkdir()
    ex = get_exercise("01")
    for student, extra in (("leaker", LEAK), ("tamperer", TAMPER)):
        ws, _ = init_workspace(root / "subs" / student)
        for f in ex.files:
            shutil.copyfile(ex.solution_dir() / f, ws / ex.id / f)
        code = ws / ex.id / ex.files[0]
        code.write_text(code.read_text() + extra)
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("HOME", str(home))
        summary = grade_class(root / "subs", root / "out", jobs=1, timeout_s=10.0, only="01")
    rows = {r["student"]: r["exercises"][ex.id] for r in summary["rows"]}
    return home, rows


def test_a_submission_writing_at_home_leaves_the_graders_home_alone(graded):
    home, rows = graded
    assert rows["leaker"]["status"] == "passed", rows[
        "leaker"
    ]  # the code works; its side effect is contained
    assert list(home.iterdir()) == []


def test_reaching_into_the_grader_is_flagged_in_the_grade(graded):
    _, rows = graded
    assert any(f.startswith("grader-internals:") for f in rows["tamperer"]["flags"]), rows[
        "tamperer"
    ]
    assert not any(f.startswith("grader-internals:") for f in rows["leaker"]["flags"])


def _entry(name: str, when: str, outcome: str) -> dict:
    return {
        "nodeid": f"test_x.py::{name}",
        "exercise": "01-x",
        "name": name,
        "when": when,
        "outcome": outcome,
        "duration": 0.0,
        "message": "boom" if outcome != "passed" else "",
    }


def test_a_test_erroring_in_its_setup_counts_as_not_passed():
    report = {
        "tests": [
            _entry("test_a", "call", "passed"),
            _entry("test_b", "setup", "error"),
        ],
        "errors": [],
        "exitstatus": 1,
    }
    res = summarise("01-x", report, 1, False)
    assert (res.status, res.passed, res.total) == ("failed", 1, 2)
    assert any("test_b" in m for m in res.messages)
