"""Find, list and parse the lessons (lessons/NN-slug/{en,ru}.md + values.json).

Numpy-free: ``imukit lesson N`` must start fast. The markdown subset is described in
lessons/FORMAT.md; :func:`parse` turns a lesson into a flat list of blocks that the
renderer (imukit.course.render) draws and the tests compare between languages.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from pathlib import Path

from imukit.errors import CourseError
from imukit.resources import data_dir

LANGS = ("en", "ru")
PLACEHOLDER = re.compile(r"\{\{\s*([a-z]+)(?::([^}]*))?\s*\}\}")
_HEADING = re.compile(r"^(#{1,3})\s+(.*?)\s*(?:\{#([a-z0-9-]+)\})?\s*$")
_LIST = re.compile(r"^(\s*)([-*]|\d+[.)])\s+(.*)$")
_DIR = re.compile(r"^(\d\d)-([a-z0-9-]+)$")

REQUIRED_SECTIONS = ("goals", "example", "summary", "try", "exercises", "sources")


# --------------------------------------------------------------------------- blocks


@dataclass
class Block:
    """One block of a lesson.

    kind: "title" | "heading" | "subheading" | "para" | "list" | "table" | "math" |
    "code" | "quote" | "placeholder".
    text: the raw text (heading text, paragraph, code, math...);
    items: list items (list), or [header, *rows] of cell strings (table);
    info: heading id, code language, list "ordered" flag, placeholder kind/arg.
    """

    kind: str
    text: str = ""
    items: list = field(default_factory=list)
    info: dict = field(default_factory=dict)


def _split_row(line: str) -> list[str]:
    line = line.strip()
    if line.startswith("|"):
        line = line[1:]
    if line.endswith("|"):
        line = line[:-1]
    return [c.strip() for c in line.split("|")]


def _is_rule(line: str) -> bool:
    return bool(re.fullmatch(r"\|?\s*:?-{2,}:?\s*(\|\s*:?-{2,}:?\s*)*\|?", line.strip()))


def parse(text: str) -> list[Block]:
    """Parse a lesson's markdown (the subset in lessons/FORMAT.md) into blocks."""
    lines = text.replace("\r\n", "\n").split("\n")
    blocks: list[Block] = []
    i = 0
    para: list[str] = []

    def flush() -> None:
        if para:
            blocks.append(Block("para", " ".join(s.strip() for s in para)))
            para.clear()

    while i < len(lines):
        line = lines[i]
        stripped = line.strip()
        if stripped.startswith("```"):
            flush()
            lang = stripped[3:].strip().lower()
            body = []
            i += 1
            while i < len(lines) and not lines[i].strip().startswith("```"):
                body.append(lines[i])
                i += 1
            if i >= len(lines):
                raise CourseError(f"a ```{lang} block is not closed; end it with ```")
            kind = "math" if lang == "math" else "code"
            blocks.append(Block(kind, "\n".join(body), info={"lang": lang}))
            i += 1
            continue
        if not stripped:
            flush()
            i += 1
            continue
        m = _HEADING.match(line)
        if m and not line.startswith(" "):
            flush()
            level = len(m.group(1))
            kind = {1: "title", 2: "heading", 3: "subheading"}[level]
            blocks.append(Block(kind, m.group(2), info={"id": m.group(3)}))
            i += 1
            continue
        if stripped.startswith("|"):
            flush()
            rows = []
            while i < len(lines) and lines[i].strip().startswith("|"):
                if not _is_rule(lines[i]):
                    rows.append(_split_row(lines[i]))
                i += 1
            blocks.append(Block("table", items=rows))
            continue
        pm = PLACEHOLDER.fullmatch(stripped)
        if pm and pm.group(1) != "value":
            flush()
            blocks.append(
                Block(
                    "placeholder",
                    stripped,
                    info={"kind": pm.group(1), "arg": (pm.group(2) or "").strip()},
                )
            )
            i += 1
            continue
        if stripped.startswith(">"):
            flush()
            quote = []
            while i < len(lines) and lines[i].strip().startswith(">"):
                quote.append(lines[i].strip()[1:].strip())
                i += 1
            blocks.append(Block("quote", " ".join(quote)))
            continue
        lm = _LIST.match(line)
        if lm:
            flush()
            ordered = lm.group(2)[0].isdigit()
            items: list[str] = []
            while i < len(lines):
                cur = lines[i]
                lm = _LIST.match(cur)
                if lm:
                    items.append(lm.group(3).strip())
                elif cur.strip() and cur.startswith((" ", "\t")) and items:
                    items[-1] += " " + cur.strip()  # continuation of the item above
                else:
                    break
                i += 1
            blocks.append(Block("list", items=items, info={"ordered": ordered}))
            continue
        para.append(line)
        i += 1
    flush()
    return blocks


def placeholders(text: str) -> list[str]:
    """Every placeholder in the text, as written inside the braces (``value:g0``...)."""
    out = []
    for m in PLACEHOLDER.finditer(text):
        out.append(m.group(1) + (":" + m.group(2).strip() if m.group(2) is not None else ""))
    return out


def structure(text: str) -> dict:
    """What must agree between the languages of one lesson (the tests compare these)."""
    blocks = parse(text)
    return {
        "sections": [b.info["id"] for b in blocks if b.kind == "heading"],
        "tables": sum(b.kind == "table" for b in blocks),
        "table_shapes": [
            (len(b.items), len(b.items[0]) if b.items else 0) for b in blocks if b.kind == "table"
        ],
        "math": sum(b.kind == "math" for b in blocks),
        "code": [b.info["lang"] for b in blocks if b.kind == "code"],
        "placeholders": sorted(placeholders(text)),
    }


# --------------------------------------------------------------------------- lessons


@dataclass(frozen=True)
class Lesson:
    """One lesson folder: ``lessons/NN-slug``."""

    number: int
    slug: str  # "barometer" (without the number)
    path: Path

    @property
    def name(self) -> str:
        """The folder name, e.g. "01-barometer"."""
        return self.path.name

    def text(self, lang: str) -> str:
        f = self.path / f"{lang}.md"
        if not f.is_file():
            raise CourseError(
                f"lesson {self.name} has no {lang}.md; try --lang {'ru' if lang == 'en' else 'en'}"
            )
        return f.read_text(encoding="utf-8")

    def title(self, lang: str) -> str:
        """The first line ``# Title`` of the lesson in that language."""
        f = self.path / f"{lang}.md"
        try:
            with f.open(encoding="utf-8") as fh:
                first = fh.readline().strip()
        except OSError:
            return self.slug
        return first.lstrip("#").strip() or self.slug

    def values(self) -> dict[str, str]:
        """The numbers the lesson quotes (values.json, written by values.py)."""
        f = self.path / "values.json"
        if not f.is_file():
            return {}
        try:
            data = json.loads(f.read_text(encoding="utf-8"))
        except ValueError as exc:
            raise CourseError(
                f"{f} is not valid JSON ({exc}); run python -m imukit.course.lesson_values"
            ) from None
        return {str(k): str(v) for k, v in data.items()}


def lessons_dir() -> Path:
    return data_dir("lessons")


def list_lessons(root: Path | None = None) -> list[Lesson]:
    """Every lesson folder, in order of its number."""
    root = lessons_dir() if root is None else Path(root)
    out = []
    for p in sorted(root.iterdir()):
        m = _DIR.match(p.name)
        if m and p.is_dir() and any((p / f"{lang}.md").is_file() for lang in LANGS):
            out.append(Lesson(int(m.group(1)), m.group(2), p))
    return out


def find_lesson(key: str | int, root: Path | None = None) -> Lesson:
    """A lesson by number (``1``, ``"01"``), slug (``"barometer"``) or folder name (``"01-barometer"``)."""
    all_lessons = list_lessons(root)
    k = str(key).strip().lower()
    for lesson in all_lessons:
        if k.isdigit() and int(k) == lesson.number:
            return lesson
        if k in (lesson.slug, lesson.name):
            return lesson
    # a unique prefix of a slug ("baro") is fine too
    hits = [le for le in all_lessons if k and le.slug.startswith(k)]
    if len(hits) == 1:
        return hits[0]
    if hits:  # "gyro": gyroscope and gyro-calibration
        names = ", ".join(f"{le.number} ({le.slug})" for le in hits)
        raise CourseError(
            f"{key!r} begins the names of {len(hits)} lessons: {names}; give more of the name or its number",
            ru=f"{key!r} подходит к {len(hits)} урокам: {names}; допишите имя или укажите номер",
        )
    names = ", ".join(f"{le.number} ({le.slug})" for le in all_lessons)
    raise CourseError(
        f"no lesson {key!r}; the lessons are: {names}",
        ru=f"нет урока {key!r}; есть такие: {names}",
    )
