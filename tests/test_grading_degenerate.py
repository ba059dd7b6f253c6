"""Students who hand in no work but code that answers one thing whatever it is asked
(0, 1, zeros or ones shaped like the input, the input itself, a ValueError): graded as a
class, every one of them scores 0 on every exercise, and an honest student keeps every point.

Each exercise's tests earned such code points before (a zero is the altitude at p0, the
input itself keeps a zero rate's attitude, a ValueError is what a refusal test wants);
each of those tests now also checks a value that only the work gives."""

from __future__ import annotations

import shutil

import pytest

from imukit.course.dev import DEGENERATE, degenerate
from imukit.course.grading import grade_class
from imukit.course.manifest import list_exercises
from imukit.course.workspace import init_workspace

pytestmark = pytest.mark.slow


def test_code_that_answers_one_thing_scores_nothing(tmp_path):
    exercises = list_exercises()
    for kind in DEGENERATE:
        ws, _ = init_workspace(tmp_path / "subs" / kind)
        for ex in exercises:
            for name, text in degenerate(ex, kind).items():
                (ws / ex.id / name).write_text(text, encoding="utf-8")
    ws, _ = init_workspace(tmp_path / "subs" / "honest")
    for ex in exercises:
        for name in ex.files:
            shutil.copyfile(ex.solution_dir() / name, ws / ex.id / name)
    summary = grade_class(tmp_path / "subs", tmp_path / "res", jobs=2)
    rows = {r["student"]: r for r in summary["rows"]}
    earned = {
        (kind, ex_id): (rec["passed"], rec["total"])
        for kind in DEGENERATE
        for ex_id, rec in rows[kind]["exercises"].items()
        if rec["points"] > 0
    }
    assert earned == {}
    assert rows["honest"]["total"] == sum(e.points for e in exercises), rows["honest"]
