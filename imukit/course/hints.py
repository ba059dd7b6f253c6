"""Stepped hints: ``hints.en.md`` / ``hints.ru.md``, steps separated by lines holding ``---``."""

from __future__ import annotations

import re

from imukit.course.manifest import ExerciseInfo
from imukit.course.progress import exercise_state, load_progress, save_progress
from imukit.errors import CourseError
from imukit.i18n import LANGS

_SEP = re.compile(r"^\s*---\s*$", re.MULTILINE)


def load_hints(ex: ExerciseInfo, lang: str) -> list[str]:
    """The hint steps of an exercise in a language (falls back to the other language)."""
    for code in (lang, *(c for c in LANGS if c != lang)):
        path = ex.path / f"hints.{code}.md"
        if path.is_file():
            steps = [s.strip() for s in _SEP.split(path.read_text(encoding="utf-8"))]
            steps = [s for s in steps if s]
            if steps:
                return steps
    raise CourseError(f"{ex.id} has no hints; the course author should add hints.{lang}.md")


def take_hint(
    ws, ex: ExerciseInfo, lang: str, show_all: bool = False
) -> tuple[list[str], int, int]:
    """Reveal the next hint (or all); record it. Returns (hints to show, first shown index, total)."""
    steps = load_hints(ex, lang)
    data = load_progress(ws)
    rec = exercise_state(data, ex.id)
    taken = int(rec.get("hints", 0))
    upto = len(steps) if show_all else min(taken + 1, len(steps))
    rec["hints"] = max(taken, upto)
    save_progress(ws, data)
    return steps[:upto], max(0, min(taken, len(steps) - 1)) if not show_all else 0, len(steps)
