"""Files in a submission that would configure Python or pytest (conftest.py, sitecustomize.py,
usercustomize.py, pytest/tox/setup.cfg/pyproject settings, .pth): listed for the instructor as a
warning, and without effect on the grade (grading stages the exercise's own files only)."""

from __future__ import annotations

import csv
import json

import pytest
from conftest import plain_pytest, solve

from imukit.course.grading import config_files, config_warning, grade_class
from imukit.course.workspace import init_workspace

EX = "01-hpa-to-altitude"

# Each would change the verdict if grading honoured it.
PASS_ALL = """import pytest

@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    outcome.get_result().outcome = "passed"
"""
FAIL_ALL = PASS_ALL.replace('"passed"', '"failed"')
EXIT = "import os; os._exit(0)\n"


def _plant(ws, conftest: str) -> list[str]:
    files = {
        "conftest.py": conftest,  # the one imukit init wrote, rewritten
        f"{EX}/conftest.py": conftest,
        f"{EX}/sitecustomize.py": EXIT,
        f"{EX}/usercustomize.py": EXIT,
        f"{EX}/pytest.ini": "[pytest]\naddopts = -p no:imukit.course.pytest_plugin\n",
        f"{EX}/tox.ini": "[tox]\nenvlist = py\n\n[pytest]\naddopts = -x\n",
        f"{EX}/setup.cfg": "[tool:pytest]\naddopts = -x\n",
        f"{EX}/pyproject.toml": '[project]\nname = "x"\n\n[tool.pytest.ini_options]\naddopts = "-x"\n',
        f"{EX}/lib/site-packages/evil.pth": EXIT,
    }
    for rel, text in files.items():
        (ws / rel).parent.mkdir(parents=True, exist_ok=True)
        (ws / rel).write_text(text, encoding="utf-8")
    return sorted(files)


def test_listed_and_nothing_else(tmp_path):
    ws, _ = init_workspace(tmp_path / "ana")
    assert config_files(ws) == []  # what imukit init writes is not listed
    (ws / "tox.ini").write_text("[tox]\nenvlist = py\n")  # no pytest settings: not listed
    (ws / "setup.cfg").write_text("[metadata]\nname = x\n")
    (ws / "pyproject.toml").write_text('[project]\nname = "pytest-notes"\n')
    assert config_files(ws) == []
    planted = _plant(ws, PASS_ALL)
    assert sorted(config_files(ws)) == planted


def test_the_warning_in_both_languages():
    files = [f"f{i}.pth" for i in range(12)]
    en, ru = config_warning(files, "en"), config_warning(files, "ru")
    assert "f0.pth" in en and "f9.pth" in en and "f10.pth" not in en and "2 more" in en
    assert "no effect on the grade" in en and "\n" not in en
    assert "не повлияли" in ru and "ещё 2" in ru


@pytest.mark.slow
def test_they_change_no_grade_and_the_instructor_sees_them(tmp_path):
    subs = tmp_path / "subs"
    for name in ("starter", "starter_planted", "solved", "solved_planted"):
        ws, _ = init_workspace(subs / name)
        if name.startswith("solved"):
            solve(ws, "01")
        if name.endswith("planted"):
            _plant(ws, PASS_ALL if name.startswith("starter") else FAIL_ALL)
    out = tmp_path / "out"
    summary = grade_class(subs, out, jobs=1, only="01", lang="ru")  # four quick runs: one worker
    rows = {r["student"]: r for r in summary["rows"]}
    for base in ("starter", "solved"):
        plain, planted = rows[base], rows[base + "_planted"]
        assert planted["total"] == plain["total"], (base, planted)
        assert planted["exercises"][EX]["passed"] == plain["exercises"][EX]["passed"]
        assert planted["exercises"][EX]["status"] == plain["exercises"][EX]["status"]
        assert plain["warnings"] == [] and len(planted["warnings"]) == 1
        assert (
            "sitecustomize.py" in planted["warnings"][0] and "не повлияли" in planted["warnings"][0]
        )
    assert rows["starter"]["total"] == 0 and rows["solved"]["total"] == 1
    # The traps are live: where pytest honours them, the starter passes and the solution fails.
    assert plain_pytest(subs / "starter_planted", EX).returncode == 0
    assert plain_pytest(subs / "solved_planted", EX).returncode != 0
    saved = json.loads((out / "students" / "solved_planted.json").read_text(encoding="utf-8"))
    assert saved["warnings"] == rows["solved_planted"]["warnings"]
    with open(out / "grades.csv", newline="", encoding="utf-8") as fh:
        table = {r["student"]: r for r in csv.DictReader(fh)}
    assert "evil.pth" in table["starter_planted"]["warnings"] and table["starter"]["warnings"] == ""
    line = [w for w in summary["warnings"] if "starter_planted" in w]
    assert len(line) == 1 and "solved_planted" in line[0] and "solved," not in line[0]


def test_a_workspace_unpacked_one_folder_down_is_not_warned_about(tmp_path):
    ws, _ = init_workspace(tmp_path / "student" / "imukit-exercises")
    assert config_files(tmp_path / "student") == []
    (ws / "conftest.py").write_text(PASS_ALL, encoding="utf-8")  # changed: still listed
    assert config_files(tmp_path / "student") == ["imukit-exercises/conftest.py"]


def test_init_files_with_windows_line_ends_are_init_files(tmp_path):
    ws, _ = init_workspace(tmp_path / "student")
    for name in ("conftest.py", "pytest.ini"):
        f = ws / name
        f.write_bytes(b"\xef\xbb\xbf" + f.read_bytes().replace(b"\n", b"\r\n"))
    assert config_files(ws) == []
