"""The student's workspace: made by ``imukit init``, one folder per exercise.

Layout::

    WORKSPACE/
      pytest.ini, conftest.py   plain ``pytest`` here behaves like ``imukit check``
      .imukit/progress.json     status, checks and hints per exercise; hashes of the tests
      .imukit/backup/           what ``imukit reset`` replaced
      01-hpa-to-altitude/       the starter file(s) and the public tests

The installed package is only read, never written.
"""

from __future__ import annotations

import hashlib
import json
import shutil
import time
from dataclasses import dataclass, field
from pathlib import Path

from imukit import __version__
from imukit.course.manifest import ExerciseInfo, get_exercise, list_exercises
from imukit.course.progress import (
    MARKER,
    PROGRESS_FILE,
    exercise_state,
    find_workspace,
    load_progress,
    save_progress,
)
from imukit.errors import CourseError

CONFTEST = '''"""Written by ``imukit init``: makes plain ``pytest`` here behave like ``imukit check``.

Do not edit: grading uses its own copy, and the same plugin.
"""

pytest_plugins = ["imukit.course.pytest_plugin"]
'''

PYTEST_INI = """# Written by imukit init: this folder is the root of your exercises.
[pytest]
addopts = -p no:cacheprovider --tb=short
python_files = test_*.py
"""

README = """# imukit exercises / упражнения imukit

    imukit exercises      the list, with your progress / список и ваш прогресс
    imukit next           the next unsolved one / следующее нерешённое
    imukit check ID       run its tests / запустить его тесты
    imukit watch          re-check on every save / проверять при каждом сохранении
    imukit hint ID        the next hint / следующая подсказка

Edit the .py file in each NN-slug/ folder where it says TODO.
Правьте .py-файл в каждой папке NN-slug/ там, где написано TODO.
Plain `pytest` here runs the same tests. / Обычный `pytest` здесь запускает те же тесты.
"""


def sha256(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def text_sha256(path: Path) -> str:
    """The hash of a text file as written on any system: a BOM and CRLF line ends (Windows,
    git's autocrlf, a zip made there) do not count as an edit."""
    raw = Path(path).read_bytes().removeprefix(b"\xef\xbb\xbf").replace(b"\r\n", b"\n")
    return hashlib.sha256(raw).hexdigest()


def test_hashes(ex: ExerciseInfo) -> dict[str, str]:
    """Hashes of an exercise's public tests, keyed by workspace-relative path."""
    return {f"{ex.id}/{p.name}": sha256(p) for p in ex.public_tests()}


def _copy_exercise(ex: ExerciseInfo, dest: Path, overwrite: bool) -> list[Path]:
    dest.mkdir(parents=True, exist_ok=True)
    written = []
    for name in ex.files:
        src = ex.starter_dir() / name
        target = dest / name
        if overwrite or not target.exists():
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(src, target)
            written.append(target)
    for src in ex.public_tests():
        target = dest / src.name
        if overwrite or not target.exists():
            shutil.copyfile(src, target)
            written.append(target)
    return written


def edited_tests(d: Path, ex: ExerciseInfo) -> list[str]:
    """Public tests whose content matches neither this course version nor the one the
    workspace was made with (``imukit init`` records their hashes). Edits never change
    the grade (fresh tests are used); the flag tells the instructor someone tried."""

    recorded: dict = {}
    try:
        data = json.loads((d.parent / MARKER / PROGRESS_FILE).read_text(encoding="utf-8"))
        recorded = data.get("test_hashes", {}) if isinstance(data, dict) else {}
    except (OSError, ValueError):
        recorded = {}
    out = []
    for t in ex.public_tests():
        mine = d / t.name
        if not mine.is_file():
            out.append(t.name)
            continue
        h = text_sha256(mine)
        if h != text_sha256(t) and h != recorded.get(f"{ex.id}/{t.name}"):
            out.append(t.name)
    return out


def _refresh_unedited_tests(ex: ExerciseInfo, folder: Path, hashes: dict[str, str]) -> list[str]:
    """Bring public tests the student never edited up to this course version, so that
    ``imukit check`` runs the tests grading will run; edited ones are left alone.
    Returns the workspace-relative paths brought up."""
    done = []
    for src in ex.public_tests():
        key, target = f"{ex.id}/{src.name}", folder / ex.id / src.name
        if not target.is_file() or key not in hashes:
            continue
        now, course = text_sha256(target), sha256(src)
        if now == hashes[key] and now != course:
            shutil.copyfile(src, target)
            hashes[key] = course
            done.append(key)
    return done


@dataclass
class Made:
    """What ``make_workspace`` did, for ``imukit init`` to say (paths are workspace-relative)."""

    folder: Path
    created: bool  # there was no workspace here before
    added: list[str] = field(default_factory=list)  # exercise ids whose folder was written
    restored: list[str] = field(default_factory=list)  # missing (or changed set-up) files put back
    updated: list[str] = field(default_factory=list)  # unedited public tests of an older course


def init_workspace(folder: Path) -> tuple[Path, int]:
    """Create (or complete) a workspace; returns (folder, number of exercises added)."""
    made = make_workspace(folder)
    return made.folder, len(made.added)


def make_workspace(folder: Path) -> Made:
    """Create (or complete) a workspace and say what was written.

    An existing workspace keeps every file the student wrote; only missing exercises and
    files are added, and public tests left as they were made are updated to this version.
    A non-empty folder that is not a workspace is refused.
    """
    folder = Path(folder).resolve()
    existing = (folder / MARKER).is_dir()
    if folder.exists() and not folder.is_dir():
        raise CourseError(
            f"{folder} is a file; give a folder name", ru=f"{folder} — это файл; укажите имя папки"
        )
    outer = find_workspace(folder.parent) if not existing else None
    if outer is not None:
        raise CourseError(
            f"{folder} would sit inside the workspace {outer}; use that one ('cd {outer} && imukit next') "
            "or choose a folder outside it",
            ru=f"{folder} оказалась бы внутри рабочей папки {outer}; работайте в ней ('cd {outer} && imukit next') "
            "или выберите папку вне её",
        )
    if folder.is_dir() and not existing and any(folder.iterdir()):
        raise CourseError(
            f"{folder} is not empty and is not an imukit workspace; choose a new folder name",
            ru=f"{folder} не пуста и не является рабочей папкой imukit; выберите новое имя папки",
        )
    made = Made(folder, created=not existing)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        (folder / MARKER).mkdir(exist_ok=True)
        for name, text in (
            ("conftest.py", CONFTEST),
            ("pytest.ini", PYTEST_INI),
            ("README.md", README),
        ):
            if existing and _text_of(folder / name) != text:
                made.restored.append(name)
            (folder / name).write_text(text, encoding="utf-8")
    except OSError as exc:
        why = exc.strerror or exc.__class__.__name__
        raise CourseError(
            f"cannot create the workspace {folder} ({why}); choose a folder you can write to, "
            "e.g. 'imukit init ~/imu'",
            ru=f"не удаётся создать рабочую папку {folder} ({why}); выберите папку, куда можно "
            "писать, например 'imukit init ~/imu'",
        ) from None
    data = load_progress(folder)

    data.setdefault("created", time.strftime("%Y-%m-%dT%H:%M:%S%z"))
    data["imukit_version"] = __version__
    hashes = data.setdefault("test_hashes", {})
    for ex in list_exercises():
        new = not (folder / ex.id).is_dir()
        copied = _copy_exercise(ex, folder / ex.id, overwrite=False)
        written = [p.relative_to(folder).as_posix() for p in copied]
        # Record the hashes of the tests written now; older copies keep their own.
        hashes.update({k: v for k, v in test_hashes(ex).items() if k in written})
        made.updated += _refresh_unedited_tests(ex, folder, hashes)
        exercise_state(data, ex.id)
        if new:
            made.added.append(ex.id)
        elif existing:
            made.restored += written
    save_progress(folder, data)
    return made


def _text_of(path: Path) -> str | None:
    try:
        return path.read_text(encoding="utf-8")  # CRLF reads as LF: not a change
    except (OSError, ValueError):
        return None


DEFAULT_FOLDER = "imukit-exercises"
"""The folder ``imukit init`` makes when given none (the lessons' name for it)."""


def require_workspace(ws: Path | None = None) -> Path:
    """The workspace around the current folder, or a clear error saying how to make one."""
    found = find_workspace(ws)
    if found is None:
        here = Path(ws) if ws is not None else Path.cwd()
        # a workspace just below (the student is one folder too high) is the likely one
        try:
            below = sorted(p.name for p in here.iterdir() if (p / MARKER / PROGRESS_FILE).is_file())
        except OSError:
            below = []
        if below:
            raise CourseError(
                f"this folder is not an exercise workspace, but {below[0]} is: cd {below[0]}",
                ru=f"эта папка — не рабочая папка упражнений, а {below[0]} — рабочая: cd {below[0]}",
            )
        raise CourseError(
            f"this folder is not an exercise workspace; run 'imukit init {DEFAULT_FOLDER}' and then "
            f"'cd {DEFAULT_FOLDER}'",
            ru=f"эта папка — не рабочая папка упражнений; выполните 'imukit init {DEFAULT_FOLDER}', "
            f"затем 'cd {DEFAULT_FOLDER}'",
        )
    return found


def exercise_dir(ws: Path, ex: ExerciseInfo) -> Path:
    d = Path(ws) / ex.id
    if not d.is_dir():
        raise CourseError(
            f"{ex.id} is missing from this workspace; run 'imukit init .' to add it back",
            ru=f"{ex.id} нет в рабочей папке; выполните 'imukit init .', чтобы вернуть его",
        )
    return d


def current_exercise(ws: Path, ref: str | None = None) -> ExerciseInfo:
    """The exercise named by ref; else the one whose folder we are in; else the next unsolved."""
    if ref:
        return get_exercise(ref)
    here = Path.cwd().resolve()
    for ex in list_exercises():
        d = (Path(ws) / ex.id).resolve()
        if here == d or d in here.parents:
            return ex
    nxt = next_unsolved(ws)
    if nxt is None:
        return list_exercises()[-1]
    return nxt


def next_unsolved(ws: Path) -> ExerciseInfo | None:
    done = load_progress(ws)["exercises"]
    for ex in list_exercises():
        if done.get(ex.id, {}).get("status") != "passed":
            return ex
    return None


def reset_exercise(ws: Path, ex: ExerciseInfo) -> Path | None:
    """Put the starter and the public tests back; the replaced files that differ from the
    course's go to .imukit/backup/ID/TIME/ (returned; None when none differed)."""
    d = exercise_dir(ws, ex)
    originals = {name: ex.starter_dir() / name for name in ex.files}
    originals.update({p.name: p for p in ex.public_tests()})
    changed = [
        n for n, src in originals.items() if (d / n).is_file() and sha256(d / n) != sha256(src)
    ]
    backup = None
    if changed:
        stamp = time.strftime("%Y%m%d-%H%M%S")
        backup = Path(ws) / MARKER / "backup" / ex.id / stamp
        n = 1
        while backup.exists():
            n += 1
            backup = backup.with_name(f"{stamp}-{n}")
        backup.mkdir(parents=True)
        for name in changed:
            shutil.copy2(d / name, backup / name)
    _copy_exercise(ex, d, overwrite=True)
    data = load_progress(ws)
    data.setdefault("test_hashes", {}).update(test_hashes(ex))
    rec = exercise_state(data, ex.id)
    # The starter is back, so the list shows it as new; "first_passed" keeps the solution open.
    rec["status"] = "new"
    rec.setdefault("resets", 0)
    rec["resets"] += 1
    save_progress(ws, data)
    return backup


def first_open_todo(path: Path) -> int | None:
    """The TODO still to write: the comment over the first ``raise NotImplementedError("TODO…")``
    a starter puts in each function (that line itself when there is none); None when every one
    is gone, whatever TODO comments are left (they are the student's to keep or delete)."""
    try:
        lines = Path(path).read_text(encoding="utf-8").splitlines()
    except (OSError, ValueError):
        return None
    for i, line in enumerate(lines, 1):
        if line.strip().startswith("raise NotImplementedError") and "TODO" in line:
            return todo_in_function(path, i)
    return None


def function_line(path: Path, name: str) -> int | None:
    """Line of ``def name`` in a file (found by parsing, so a comment does not count), or None."""
    node = _function(path, lambda f: f.name == name)
    return None if node is None else node.lineno


def todo_in_function(path: Path, line: int) -> int:
    """The first TODO line of the function around ``line`` (the comment that says what to
    write, above the ``raise NotImplementedError`` of a starter), else ``line`` itself."""
    node = _function(path, lambda f: f.lineno <= line <= (f.end_lineno or f.lineno))
    if node is None:
        return line
    text = Path(path).read_text(encoding="utf-8").splitlines()
    for i in range(node.lineno, (node.end_lineno or node.lineno) + 1):
        if "TODO" in text[i - 1]:
            return i
    return line


def _function(path: Path, match):
    import ast

    try:
        tree = ast.parse(Path(path).read_text(encoding="utf-8"))
    except (OSError, SyntaxError, ValueError):
        return None
    found = [
        n
        for n in ast.walk(tree)
        if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)) and match(n)
    ]
    return min(found, key=lambda n: (n.end_lineno or n.lineno) - n.lineno) if found else None


def where_to_edit(ws: Path, ex: ExerciseInfo, res) -> tuple[Path, int | None]:
    """The file and line a failed check (a CheckResult) points at: the place its report gives
    as data (where the code raised, or the function the check called), else the first TODO
    still to write."""
    for place in res.places:
        name = place.get("file")
        if name not in ex.files:
            continue
        f = ws / ex.id / name
        if place.get("line"):
            line = int(place["line"])
            return f, todo_in_function(f, line) if place.get("todo") else line
        if place.get("function"):
            return f, function_line(f, place["function"])
    f = ws / ex.id / ex.files[0]
    return f, first_open_todo(f)


def next_step(ws: Path, ex: ExerciseInfo) -> tuple[Path, str, int | None]:
    """Where ``imukit next`` sends the student in ``ex``: (file, why, line). ``why`` is
    "check" (the last check failed at that line and the file is as it was then), "todo" (the
    first TODO still to write), "failed" (nothing left to write, and the last check failed)
    or "" (nothing left to write, not checked since)."""
    rec = load_progress(ws)["exercises"].get(ex.id, {})
    place = rec.get("last_place")  # progress.json is the student's file: every field checked
    if rec.get("status") == "failed" and isinstance(place, dict) and place.get("file") in ex.files:
        f, line = Path(ws) / ex.id / place["file"], place.get("line")
        if isinstance(line, int) and f.is_file() and text_sha256(f) == place.get("sha256"):
            return f, "check", line
    f = Path(ws) / ex.id / ex.files[0]
    line = first_open_todo(f)
    if line:
        return f, "todo", line
    return f, "failed" if rec.get("status") == "failed" else "", None
