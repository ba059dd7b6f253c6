"""The exercise manifest: every ``exercises/NN-slug/exercise.toml``, read without numpy.

An exercise folder holds::

    exercise.toml      id, lesson, points, timeout, titles, files, forbidden imports
    starter/           the files a student edits (with TODO markers)
    solution/          the reference solution, same file names as starter/
    tests/             public tests, copied into the workspace
    hidden/            instructor tests, used only by ``imukit grade`` and ``imukit dev check``
    hints.en.md        stepped hints, separated by lines holding only ``---``
    hints.ru.md
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from pathlib import Path

from imukit.i18n import tr
from imukit.resources import data_dir

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

from imukit.errors import CourseError


@dataclass(frozen=True)
class ExerciseInfo:
    """One exercise as its ``exercise.toml`` describes it.

    ``files`` are the starter files the student edits (relative to the exercise
    folder in the workspace); ``forbidden`` are dotted names (modules or functions
    of the library) a submission must not import, because the exercise asks to
    write them.
    """

    id: str
    lesson: int
    points: float
    title_en: str
    title_ru: str
    timeout_s: float
    path: Path
    files: tuple[str, ...] = ()
    forbidden: tuple[str, ...] = ()
    memory_mb: int = 1024
    order: int = 0
    topics: tuple[str, ...] = field(default=())

    def title(self, lang: str | None = None) -> str:
        """The title in the requested (or the locale's) language."""
        return tr(self.title_en, self.title_ru, lang)

    @property
    def number(self) -> int:
        """The NN of the folder name."""
        return self.order

    @property
    def slug(self) -> str:
        return self.id.split("-", 1)[1] if "-" in self.id else self.id

    def public_tests(self) -> list[Path]:
        d = self.path / "tests"
        return sorted(d.glob("test_*.py")) if d.is_dir() else []

    def hidden_tests(self) -> list[Path]:
        d = self.path / "hidden"
        return sorted(d.glob("test_*.py")) if d.is_dir() else []

    def starter_dir(self) -> Path:
        return self.path / "starter"

    def solution_dir(self) -> Path:
        return self.path / "solution"


def exercises_root() -> Path:
    """The folder holding every exercise (inside the wheel, or the checkout's exercises/)."""
    return data_dir("exercises")


def _read(folder: Path) -> ExerciseInfo:
    toml = folder / "exercise.toml"
    try:
        data = tomllib.loads(toml.read_text(encoding="utf-8"))
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise CourseError(
            f"{toml}: cannot read the exercise manifest ({exc}); fix the file"
        ) from exc
    try:
        order = int(folder.name.split("-", 1)[0])
    except ValueError:
        raise CourseError(f"{folder}: an exercise folder must be named NN-slug") from None
    missing = [
        k for k in ("id", "lesson", "points", "title_en", "title_ru", "files") if k not in data
    ]
    if missing:
        raise CourseError(f"{toml}: missing keys {', '.join(missing)}; add them")
    if data["id"] != folder.name:
        raise CourseError(f"{toml}: id {data['id']!r} must equal the folder name {folder.name!r}")
    return ExerciseInfo(
        id=str(data["id"]),
        lesson=int(data["lesson"]),
        points=float(data["points"]),
        title_en=str(data["title_en"]),
        title_ru=str(data["title_ru"]),
        timeout_s=float(data.get("timeout", 10)),
        path=folder,
        files=tuple(data["files"]),
        forbidden=tuple(data.get("forbidden", ())),
        memory_mb=int(data.get("memory_mb", 1024)),
        order=order,
        topics=tuple(data.get("topics", ())),
    )


_CACHE: dict[Path, list[ExerciseInfo]] = {}


def list_exercises(root: Path | None = None) -> list[ExerciseInfo]:
    """Every exercise, in NN order."""
    root = exercises_root() if root is None else Path(root)
    key = root.resolve()
    if key not in _CACHE:
        folders = sorted(
            p for p in root.iterdir() if p.is_dir() and (p / "exercise.toml").is_file()
        )
        _CACHE[key] = [_read(p) for p in folders]
    return list(_CACHE[key])


def exercises_for_lesson(n: int, root: Path | None = None) -> list[ExerciseInfo]:
    """The exercises that practise lesson ``n``."""
    return [e for e in list_exercises(root) if e.lesson == int(n)]


def get_exercise(ref: str, root: Path | None = None) -> ExerciseInfo:
    """Find an exercise by its id (``01-hpa-to-altitude``), its number (``1``, ``01``) or its slug."""
    ref = str(ref).strip().strip("/")
    ref = ref.rsplit("/", 1)[-1]
    items = list_exercises(root)
    for e in items:
        if ref == e.id or ref == e.slug:
            return e
    if ref.isdigit():
        for e in items:
            if e.order == int(ref):
                return e
    # the file a student edits (tilt.py: "check tilt"), then a part of the id
    by_file = [e for e in items if ref and any(Path(f).stem == ref for f in e.files)]
    if len(by_file) == 1:
        return by_file[0]
    matches = [e for e in items if ref and ref in e.id]
    if len(matches) == 1:
        return matches[0]
    if len(matches) > 1:
        ids = ", ".join(e.id for e in matches)
        raise CourseError(
            f"{ref!r} matches several exercises ({ids}); give its number",
            ru=f"{ref!r} подходит к нескольким упражнениям ({ids}); укажите номер",
        )

    raise CourseError(
        f"no exercise {ref!r}; run 'imukit exercises' to see the list",
        ru=f"упражнения {ref!r} нет; список — 'imukit exercises'",
    )
