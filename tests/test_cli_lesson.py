"""The ``imukit lesson`` and ``imukit demo`` commands."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from imukit.course import render
from imukit.course.lessons import list_lessons
from imukit.plots.registry import DEMOS

REPO = Path(__file__).resolve().parents[1]


def _renderable_lesson():
    """A lesson whose values.json is complete (lesson 2 unless the course changes)."""
    from imukit.course.lessons import placeholders

    for lesson in list_lessons():
        values = lesson.values()
        keys = {
            p.split(":", 1)[1] for p in placeholders(lesson.text("en")) if p.startswith("value:")
        }
        if values and keys <= set(values):
            return lesson
    pytest.skip("no lesson has its values.json yet")


def test_lesson_lists_every_lesson_in_both_languages(run_cli):
    code, out, _ = run_cli("lesson", "--lang", "en")
    assert code == 0
    for lesson in list_lessons():
        assert lesson.title("en") in out
    code, out, _ = run_cli("lesson", "--lang", "ru")
    assert code == 0
    assert "Урок" in out
    for lesson in list_lessons():
        assert lesson.title("ru") in out


@pytest.mark.parametrize("lang", ["en", "ru"])
def test_lesson_list_fits_a_60_column_terminal(run_cli, lang):
    code, out, _ = run_cli("lesson", "--lang", lang, env={"COLUMNS": "60"})
    assert code == 0 and max(len(line) for line in out.splitlines()) <= 60
    words = set(out.split())
    for lesson in list_lessons():
        assert set(lesson.title(lang).split()) <= words  # wrapped, not cut
    assert "imukit lesson 1 --demo" in out


def test_lesson_list_shows_demos_and_progress(run_cli, monkeypatch):
    import imukit.course.progress as progress

    monkeypatch.setattr(progress, "lesson_progress", lambda ws=None: {2: (1, 3)})
    code, out, _ = run_cli("lesson", "--lang", "en")
    assert code == 0
    assert "Exercises" in out and "1/3" in out
    assert "accel" in out  # lesson 2's demo


def test_lesson_renders_by_number_and_by_name(run_cli):
    lesson = _renderable_lesson()
    code, by_number, err = run_cli(
        "lesson", str(lesson.number), "--plain", "--no-pager", "--lang", "en"
    )
    assert code == 0, err
    assert by_number.startswith(lesson.title("en"))
    code, by_name, _ = run_cli("lesson", lesson.slug, "--plain", "--no-pager", "--lang", "en")
    assert by_name == by_number
    code, ru, _ = run_cli("lesson", str(lesson.number), "--plain", "--no-pager", "--lang", "ru")
    assert code == 0 and ru.startswith(lesson.title("ru"))


def test_rich_output_without_a_terminal_has_no_colour_codes(run_cli):
    lesson = _renderable_lesson()
    code, out, _ = run_cli("lesson", str(lesson.number), "--no-pager", "--lang", "en")
    assert code == 0
    assert "\x1b[" not in out  # captured stdout is not a terminal
    assert "╭" in out  # but boxes are drawn


def test_language_comes_from_the_locale(run_cli):
    lesson = _renderable_lesson()
    code, out, _ = run_cli(
        "lesson",
        str(lesson.number),
        "--plain",
        "--no-pager",
        env={"LANG": "ru_RU.UTF-8"},
    )
    assert code == 0 and out.startswith(lesson.title("ru"))


def test_unknown_lesson_is_one_clear_line(run_cli):
    code, out, err = run_cli("lesson", "nonsense")
    assert code == 1
    assert err.count("\n") == 1 and "the lessons are" in err
    assert "barometer" in err or "1 (" in err


def test_unknown_names_are_reported_in_the_users_language(run_cli):
    code, _, err = run_cli("lesson", "nonsense", "--lang", "ru")
    assert code == 1 and "нет урока" in err and err.count("\n") == 1
    code, _, err = run_cli("demo", "nonsense", "--lang", "ru")
    assert code == 1 and "нет демонстрации" in err and "drift" in err


def test_unknown_language_is_refused(run_cli):
    code, _, err = run_cli("lesson", "1", "--lang", "de")
    assert code == 1 and "'en' or 'ru'" in err


def test_demo_lists_every_demo(run_cli):
    code, out, _ = run_cli("demo", "--lang", "en")
    assert code == 0
    for d in DEMOS:
        assert d.name in out and d.title("en") in out
    code, out, _ = run_cli("demo", "--lang", "ru")
    assert DEMOS[0].title("ru") in out


def test_unknown_demo_is_one_clear_line(run_cli):
    code, _, err = run_cli("demo", "nonsense")
    assert code == 1
    assert err.count("\n") == 1 and "drift" in err


def test_demo_refuses_a_bad_suffix_before_drawing(run_cli, tmp_path):
    code, _, err = run_cli("demo", "drift", "--save", str(tmp_path / "x.jpg"))
    assert code == 1 and ".png" in err
    assert not (tmp_path / "x.jpg").exists()
    # the suffixes read as a list, not ".png или .svg или .pdf"
    code, _, err = run_cli("demo", "drift", "--save", str(tmp_path / "x.jpg"), "--lang", "ru")
    assert code == 1 and "на .png, .svg или .pdf" in err, err


def test_pager_only_for_a_terminal_and_a_long_text(monkeypatch, capsys):
    paged = []
    monkeypatch.setattr(render, "_page", lambda text: paged.append(text) or True)
    monkeypatch.setattr(
        render.shutil, "get_terminal_size", lambda fallback=None: os.terminal_size((80, 10))
    )
    long_text = "line\n" * 50
    render.show(long_text)  # captured stdout: not a terminal
    assert not paged and capsys.readouterr().out == long_text
    monkeypatch.setattr(sys.stdout, "isatty", lambda: True)
    render.show("short\n")
    assert not paged
    render.show(long_text)
    assert paged == [long_text]
    render.show(long_text, pager=False)
    assert len(paged) == 1


def test_the_pager_is_told_the_text_is_utf8(monkeypatch, tmp_path):
    # under a locale that is named but not installed, less would show Cyrillic as <D0><A3>
    pager = tmp_path / "pager.py"
    pager.write_text(
        "import os, sys\n"
        f"open({str(tmp_path / 'seen')!r}, 'wb').write(os.environ.get('LESSCHARSET', '-').encode()"
        " + b'|' + sys.stdin.buffer.read())\n"
    )
    monkeypatch.setenv("PAGER", f"{sys.executable} {pager}")
    monkeypatch.delenv("LESSCHARSET", raising=False)
    monkeypatch.setattr(render.sys, "stdout", type("Out", (), {"encoding": "utf-8"})())
    assert render._page("Урок 5\n")
    assert (tmp_path / "seen").read_bytes() == "utf-8|Урок 5\n".encode()


def _imported_modules(*args: str) -> set[str]:
    """Modules imported by ``imukit ARGS`` in a fresh interpreter (python -X importtime)."""
    env = dict(os.environ, COLUMNS="100", MPLBACKEND="Agg")
    proc = subprocess.run(
        [sys.executable, "-X", "importtime", "-m", "imukit", *args],
        capture_output=True,
        text=True,
        timeout=60,
        env=env,
        cwd=REPO,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    names = set()
    for line in proc.stderr.splitlines():
        if line.startswith("import time:") and "|" in line:
            names.add(line.rsplit("|", 1)[1].strip())
    return names


@pytest.mark.parametrize("style", [["--plain"], []], ids=["plain", "rich"])
def test_reading_a_lesson_imports_neither_numpy_nor_matplotlib(style):
    lesson = _renderable_lesson()
    names = _imported_modules("lesson", str(lesson.number), "--no-pager", "--lang", "en", *style)
    assert "imukit.course.render" in names
    heavy = sorted(n for n in names if n.split(".")[0] in ("numpy", "matplotlib", "scipy"))
    assert not heavy, f"imukit lesson imported {heavy[:5]}"


def test_reading_a_lesson_does_not_import_pydantic():
    """typer would import pydantic (~0.1 s) to coerce options; the lesson command skips it."""
    lesson = _renderable_lesson()
    names = _imported_modules("lesson", str(lesson.number), "--plain", "--no-pager", "--lang", "ru")
    assert not any(n.split(".")[0] == "pydantic" for n in names)


def test_lesson_one_imports_neither_numpy_nor_matplotlib():
    from imukit.course.lessons import find_lesson, placeholders

    one = find_lesson(1)
    keys = {p.split(":", 1)[1] for p in placeholders(one.text("en")) if p.startswith("value:")}
    if not keys <= set(one.values()):
        pytest.skip("lesson 1's values.json waits for imukit.analysis.baro")
    names = _imported_modules("lesson", "1", "--plain", "--no-pager")
    heavy = sorted(n for n in names if n.split(".")[0] in ("numpy", "matplotlib"))
    assert not heavy, f"imukit lesson 1 imported {heavy[:5]}"


def test_sys_modules_after_lesson_one_hold_no_numpy_or_matplotlib():
    """The same check through sys.modules, in the process that rendered the lesson."""
    code = (
        "import sys\n"
        "from imukit.cli.app import main\n"
        "try:\n"
        "    main(['lesson', '1', '--no-pager', '--lang', 'ru'])\n"
        "except SystemExit as exc:\n"
        "    code = exc.code\n"
        "heavy = sorted(m for m in sys.modules if m.split('.')[0] in ('numpy', 'matplotlib'))\n"
        "sys.stderr.write(f'EXIT={code} HEAVY={heavy}\\n')\n"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=60, cwd=REPO
    )
    last = proc.stderr.strip().splitlines()[-1]
    if "EXIT=1" in last and "values.json" in proc.stderr:
        pytest.skip("lesson 1's values.json is not generated yet")
    assert last == "EXIT=0 HEAVY=[]", proc.stderr[-1000:]
    # the comparison table came through the numpy-free path (imukit.sensors' __init__ not run)
    from imukit.course.render import localize_number
    from imukit.sensors.tables import comparison

    _, rows = comparison("baro", ["lps331ap", "bmp280"], "ru")
    assert all(localize_number(cell, "ru") in proc.stdout for cell in rows[-1][1:])


def test_listing_imports_neither_numpy_nor_matplotlib():
    names = _imported_modules("lesson")
    assert not any(n.split(".")[0] in ("numpy", "matplotlib") for n in names)
    names = _imported_modules("demo")
    assert not any(n.split(".")[0] in ("numpy", "matplotlib") for n in names)
