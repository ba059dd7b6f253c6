"""What a student reads when the code gives the checks nothing to judge: a missing return,
a program ended instead of a value returned (the messages an attempt to stop the tests gets,
which an honest beginner's slip gets too)."""

from __future__ import annotations

import shutil

import pytest

from imukit.course.expect import close
from imukit.course.manifest import get_exercise
from imukit.course.workspace import init_workspace


@pytest.mark.parametrize(
    "got,en,ru",
    [
        (None, "height: got None — is a return missing?", "высота: получено None — не пропущен"),
        ([1.0, None], "height: the result holds None", "высота: в результате есть None"),
        (float("nan"), "height: the result holds NaN or infinity", "высота: в результате есть NaN"),
    ],
)
def test_a_missing_return_is_named_not_called_nan(monkeypatch, got, en, ru):
    want = [1.0, 2.0] if isinstance(got, list) else 1.0
    for lang, words in (("en", en), ("ru", ru)):
        monkeypatch.setenv("IMUKIT_LANG", lang)
        with pytest.raises(AssertionError) as e:
            close(("height", "высота"), got, want, 1e-9, "m")
        assert str(e.value).startswith(words), str(e.value)


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    """One class, graded once in Russian: exercise 01 ended at import (sys.exit, Ctrl-C's
    exception) and solved, and 02 returning None (was two gradings)."""
    from imukit.course.grading import grade_class

    root = tmp_path_factory.mktemp("messages")
    ex = get_exercise("01")
    tails = {
        "exits": "import sys\nsys.exit(0)\n",
        "interrupts": "raise KeyboardInterrupt\n",
        "honest": None,
    }
    for name, tail in tails.items():
        ws, _ = init_workspace(root / "subs" / name)
        shutil.rmtree(ws / get_exercise("02").id)  # not handed in: not run
        f = ws / ex.id / "altitude.py"
        if tail is None:
            shutil.copyfile(ex.solution_dir() / f.name, f)
        else:
            f.write_text(f.read_text() + tail)
    ws, _ = init_workspace(root / "subs" / "none")
    shutil.rmtree(ws / ex.id)
    _returns_none(ws)
    summary = grade_class(root / "subs", root / "res", jobs=1, only="01,02", lang="ru")
    return {r["student"]: r["exercises"] for r in summary["rows"]}


@pytest.mark.slow
def test_ending_the_program_at_import_is_said_in_the_students_words(graded):
    ex = get_exercise("01")
    rows = {n: graded[n][ex.id] for n in ("exits", "interrupts", "honest")}
    assert rows["honest"]["points"] == 1
    exits, interrupts = (" ".join(rows[n]["messages"]) for n in ("exits", "interrupts"))
    assert rows["exits"]["points"] == rows["interrupts"]["points"] == 0
    assert "SystemExit (sys.exit() или exit() завершают всю программу" in exits, exits
    assert "KeyboardInterrupt (то, что бросает Ctrl-C" in interrupts, interrupts
    assert "E   " not in interrupts and "student." not in interrupts, interrupts
    assert "altitude.py, строка" in exits and "altitude.py, строка" in interrupts


def test_check_warns_about_imukits_own_code_as_grading_flags_it(ws, run_cli):
    ex = get_exercise("01")
    shutil.copyfile(ex.solution_dir() / "altitude.py", ws / ex.id / "altitude.py")
    f = ws / ex.id / "altitude.py"
    f.write_text(f.read_text() + "\nfrom imukit.sim.earth import altitude_at  # noqa\n")
    for lang, words in (
        ("en", "uses imukit.sim.earth.altitude_at: no exercise needs imukit's"),
        ("ru", "использует imukit.sim.earth.altitude_at: ни одному упражнению"),
    ):
        code, out, _ = run_cli("check", "01", "--lang", lang)
        assert code == 0 and words in " ".join(out.split()), out


def _returns_none(ws) -> None:
    ex = get_exercise("02")
    f = ws / ex.id / "bmp280.py"
    text = (ex.solution_dir() / f.name).read_text()
    f.write_text(text.replace("return t / 100.0, t_fine", "return None"))


def test_a_none_the_test_unpacks_names_the_function_that_returned_it(ws, run_cli):
    # `t, _ = compensate_temperature(...)` of a None: Python's TypeError names neither
    _returns_none(ws)
    for lang, words in (
        ("en", "compensate_temperature returned None — is a return missing?"),
        ("ru", "функция compensate_temperature вернула None — не пропущен ли return?"),
    ):
        code, out, _ = run_cli("check", "02", "--lang", lang)
        flat = " ".join(out.split())
        assert code != 0 and words in flat and "NoneType" not in flat, out


@pytest.mark.slow
def test_a_none_the_test_unpacks_is_named_in_grading_too(graded):
    messages = " ".join(graded["none"]["02-bmp280-temperature"]["messages"])
    assert "функция compensate_temperature вернула None" in messages, messages
