"""Students who hand in no work but code that answers one thing whatever it is asked
(0, 1, zeros or ones shaped like the input, the input itself, a ValueError): graded as a
class, every one of them scores 0 on every exercise, and an honest student keeps every point.

Each exercise's tests earned such code points before (a zero is the altitude at p0, the
input itself keeps a zero rate's attitude, a ValueError is what a refusal test wants);
each of those tests now also checks a value that only the work gives.

The default run grades each kind on a third of the exercises, so that every kind and every
exercise is graded once (18 runs); the sweep (``pytest -m sweep``) grades every kind on every
exercise (108 runs, 21 s)."""

from __future__ import annotations

import shutil

import pytest

from imukit.course.dev import DEGENERATE, degenerate
from imukit.course.grading import grade_class
from imukit.course.manifest import list_exercises
from imukit.course.workspace import init_workspace

pytestmark = pytest.mark.slow


def _graded(tmp_path, pairs: set[tuple[str, str]]) -> None:
    """Grade a class of one student per kind, handing in that kind's code for the exercises
    ``pairs`` give it (the others' folders left out: not run), and an honest student."""
    exercises = list_exercises()
    for kind in DEGENERATE:
        ws, _ = init_workspace(tmp_path / "subs" / kind)
        for ex in exercises:
            if (kind, ex.id) not in pairs:
                shutil.rmtree(ws / ex.id)
                continue
            for name, text in degenerate(ex, kind).items():
                (ws / ex.id / name).write_text(text, encoding="utf-8")
    ws, _ = init_workspace(tmp_path / "subs" / "honest")
    for ex in exercises:
        for name in ex.files:
            shutil.copyfile(ex.solution_dir() / name, ws / ex.id / name)
    summary = grade_class(tmp_path / "subs", tmp_path / "res", jobs=2)
    rows = {r["student"]: r for r in summary["rows"]}
    ran = {
        (kind, ex_id)
        for kind in DEGENERATE
        for ex_id, rec in rows[kind]["exercises"].items()
        if rec["status"] != "missing" and rec["total"] > 0
    }
    assert ran == pairs  # each pair's tests ran: none failed to start
    earned = {
        (kind, ex_id): (rec["passed"], rec["total"])
        for kind in DEGENERATE
        for ex_id, rec in rows[kind]["exercises"].items()
        if rec["points"] > 0
    }
    assert earned == {}
    assert rows["honest"]["total"] == sum(e.points for e in exercises), rows["honest"]


def test_code_that_answers_one_thing_scores_nothing(tmp_path):
    # exercise i gets kind i mod 6: among them 01 a zero (the altitude at p0) and 12 a
    # ValueError (what its refusal of a missing face wants)
    kinds = list(DEGENERATE)
    pairs = {(kinds[i % len(kinds)], ex.id) for i, ex in enumerate(list_exercises())}
    assert {k for k, _ in pairs} == set(kinds)
    assert {("zero", "01-hpa-to-altitude"), ("value_error", "12-six-position-recording")} <= pairs
    _graded(tmp_path, pairs)


@pytest.mark.sweep
def test_code_that_answers_one_thing_scores_nothing_on_any_exercise(tmp_path):
    _graded(tmp_path, {(kind, ex.id) for kind in DEGENERATE for ex in list_exercises()})
