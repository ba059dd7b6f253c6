"""Grading started from inside a student's folder: that folder's files do not reach the judge.

``python -m`` puts the current folder first on sys.path; the judge and the sandbox used to
start in the grader's current folder, so a numpy.py (or an imukit/ folder) there was imported
by the judge instead of the real one. They now start in an empty folder of their own.
"""

from __future__ import annotations

import pytest
from conftest import solve

from imukit.course.grading import grade_class
from imukit.course.workspace import init_workspace

EX = "01-hpa-to-altitude"
SHADOW = "raise ImportError('a numpy.py in the folder grading was started from')\n"


@pytest.mark.slow
def test_the_graders_folder_is_not_on_the_judges_path(tmp_path, monkeypatch):
    subs = tmp_path / "subs"
    for name in ("starter", "solved"):
        ws, _ = init_workspace(subs / name)
        if name == "solved":
            solve(ws, "01")
        (ws / "numpy.py").write_text(SHADOW, encoding="utf-8")
    monkeypatch.chdir(subs / "solved")  # the instructor grades from inside a student's folder
    summary = grade_class(subs, tmp_path / "out", jobs=1, only="01", lang="en")
    rows = {r["student"]: r for r in summary["rows"]}
    assert rows["solved"]["total"] == 1 and rows["starter"]["total"] == 0
    assert rows["solved"]["exercises"][EX]["status"] == "passed", rows["solved"]["exercises"][EX]
