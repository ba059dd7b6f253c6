"""Draw a lesson in the terminal: rich (colours, tables, boxes) or plain text.

Numpy-free and matplotlib-free. Reads only the lesson's markdown and values.json;
tables come from imukit.sensors.tables, demo lines from imukit.plots.registry and the
exercise list from imukit.course.manifest / progress (all numpy-free, imported lazily).
Plain mode does not import rich at all. The markdown subset: lessons/FORMAT.md.
"""

from __future__ import annotations

import os
import re
import shutil
import sys

from imukit.course.lessons import PLACEHOLDER, Block, Lesson, parse
from imukit.course.progress import lesson_progress
from imukit.errors import CourseError
from imukit.i18n import Text, count, number_text, tr
from imukit.plots.registry import get

MAX_WIDTH = 100
_INLINE = re.compile(r"(\*\*[^*]+\*\*|`[^`]+`|(?<![\w*])\*[^*\s][^*]*\*(?![\w*]))")


# --------------------------------------------------------------------------- placeholders


_HYPHEN_MINUS = re.compile(r"(?<![\w.])-(?=\d)")
_VALUE_UNIT = re.compile(r"(\{\{\s*value:[^}]*\}\}) (?=[^\W\d_]|[%°µ±])")
_EQUALS_VALUE = re.compile(r"(\S) ([=≈]) (?=\{\{\s*value:)")


def localize_number(value: str, lang: str | None) -> str:
    """Typeset a number for text: a true minus sign; in Russian a decimal comma (``9,81``).

    values.json keeps ``-9.81``; code blocks get the raw value (Python needs it).
    """
    value = _HYPHEN_MINUS.sub("−", value)
    return number_text(value, lang)


def fill_values(
    text: str, values: dict[str, str], lesson: Lesson | None = None, lang: str | None = None
) -> str:
    """Replace inline placeholders: ``{{value:KEY}}`` by the value, ``{{demo:NAME}}`` by its command.

    With ``lang="ru"`` numbers get a decimal comma; code blocks pass ``lang=None`` (Python needs the point).
    """

    def sub(m: re.Match) -> str:
        kind, arg = m.group(1), (m.group(2) or "").strip()
        if kind == "value":
            if arg not in values:
                where = lesson.name if lesson else "this lesson"
                raise CourseError(
                    f"{where} quotes {{{{value:{arg}}}}} but its values.json has no such key; "
                    "run python -m imukit.course.lesson_values"
                )
            return values[arg] if lang is None else localize_number(values[arg], lang)
        if kind == "demo":
            return f"`imukit demo {arg}`"
        return m.group(0)

    if lang is not None:
        # keep a number on the same line as its unit ("55 µT"): a no-break space
        text = _VALUE_UNIT.sub("\\1\u00a0", text)
        text = _EQUALS_VALUE.sub("\\1\u00a0\\2\u00a0", text)  # "p₀ = 1013 hPa" too
    return PLACEHOLDER.sub(sub, text)


def comparison_table(arg: str, lang: str) -> tuple[list[str], list[list[str]]]:
    """``{{table:KIND:chip1,chip2}}`` -> (header, rows) from imukit.sensors.tables."""
    parts = arg.split(":")
    if len(parts) != 2 or not parts[1]:
        raise CourseError(
            f"bad table placeholder {{{{table:{arg}}}}}; write {{{{table:KIND:chip1,chip2}}}}"
        )
    kind, chips = parts[0].strip(), [c.strip() for c in parts[1].split(",") if c.strip()]
    from imukit.sensors.tables import comparison  # only lessons with a table pay for it

    header, rows = comparison(kind, chips, lang)
    # the same typesetting as the lesson's own numbers (decimal comma in Russian)
    return [str(h) for h in header], [[localize_number(str(c), lang) for c in row] for row in rows]


def demo_line(name: str, lang: str) -> str:
    """The sentence that names a demo and how to draw it."""
    demo = get(name)
    return tr(
        f"Demo: {demo.title('en')} — draw it with `imukit demo {name}` (or `imukit demo {name} --save {name}.png`).",
        f"Демонстрация: {demo.title('ru')} — нарисуйте её командой `imukit demo {name}` "
        f"(или `imukit demo {name} --save {name}.png --lang ru`).",
        lang,
    )


def _points(points: float) -> Text:
    return count(points, ("point", "points"), ("балл", "балла", "баллов"))


def exercise_lines(number: int, lang: str) -> list[str]:
    """The lesson's exercises (from the manifest) and the progress in the current workspace."""
    # the manifest (tomllib) only for a lesson page: `imukit lesson` lists without it
    from imukit.course.manifest import exercises_for_lesson

    items = exercises_for_lesson(number)
    if not items:
        return [
            tr(
                "This lesson has no graded exercises; `imukit exercises` lists all of them.",
                "К этому уроку нет проверяемых упражнений; `imukit exercises` выводит все упражнения.",
                lang,
            )
        ]
    lines = []
    for ex in items:
        title = ex.title(lang) or ex.id
        points = getattr(ex, "points", None)
        # a no-break space: "(1 point)" is not split across two lines
        pts = " (" + _points(points).render(lang).replace(" ", "\u00a0") + ")" if points else ""
        lines.append(f"`{ex.id}` — {title}{pts}")
    progress = None
    try:
        progress = lesson_progress()
    except Exception:  # a broken workspace must not stop the lesson from rendering
        progress = None
    if progress and number in progress:
        solved, total = progress[number]
        lines.append(
            tr(
                f"Progress: {solved} of {total} solved.",
                f"Прогресс: решено {solved} из {total}.",
                lang,
            )
        )
    else:
        lines.append(
            tr(
                "Start with `imukit init` (makes the workspace imukit-exercises/), then "
                "`cd imukit-exercises` and `imukit next`, `imukit check`, `imukit hint`.",
                "Начните с `imukit init` (создаёт рабочую папку imukit-exercises/), затем "
                "`cd imukit-exercises` и `imukit next`, `imukit check`, `imukit hint`.",
                lang,
            )
        )
    return lines


# --------------------------------------------------------------------------- plain text


def _plain_inline(text: str) -> str:
    def sub(m: re.Match) -> str:
        s = m.group(0)
        if s.startswith("**"):
            return s[2:-2]
        if s.startswith("`"):
            return s[1:-1]
        return s[1:-1]

    return _INLINE.sub(sub, text)


_WORD = re.compile(r"(?:`[^`]*`|[^ \t\n`])+")


def _split_marks(m: re.Match) -> str:
    """**a b** -> **a** **b**: a line may then break between the words of a bold phrase."""
    span = m.group(0)
    if span.startswith("`"):
        return span
    mark = "**" if span.startswith("**") else "*"
    return " ".join(f"{mark}{w}{mark}" for w in span[len(mark) : -len(mark)].split())


def lines_of(text: str, width: int, measure=len, markup: bool = True) -> list[str]:
    """A paragraph (inline markup kept) in lines of at most ``width`` cells, never breaking
    inside a `code span` nor at a no-break space (a number and its unit).

    rich and textwrap break a line at any space, also inside `imukit demo drift --save
    drift.png`, which then no longer runs when copied; a span longer than a line stands on
    a line of its own. ``markup=False``: the text is printed as it is, backticks included.
    """
    words = _WORD.findall(_INLINE.sub(_split_marks, text) if markup else text)
    lines: list[str] = []
    cur, used = [], 0
    for w in words:
        n = measure(_plain_inline(w) if markup else w)
        if cur and used + 1 + n > width:
            lines.append(" ".join(cur))
            cur, used = [], 0
        used += n + (1 if cur else 0)
        cur.append(w)
    if cur:
        lines.append(" ".join(cur))
    return lines or [""]


def _plain_table(rows: list[list[str]], indent: str = "  ", width: int | None = None) -> list[str]:
    """Columns aligned with spaces, a rule under the header; cells wrap to fit ``width``."""
    import textwrap

    n = max(len(r) for r in rows)
    rows = [r + [""] * (n - len(r)) for r in rows]
    widths = [max(len(r[j]) for r in rows) for j in range(n)]
    if width is not None:
        # as the rich table (fit_widths): no column narrower than its longest word, a value
        # and its unit one word as textwrap keeps them ("1.3 / 5", "0.6 °/ / s" were broken)
        joined = [[c.replace("\u00a0", "_") for c in r] for r in rows]
        widths = fit_widths(joined, width - len(indent), gap=2) or widths
    out = []
    for k, r in enumerate(rows):
        cells = [
            textwrap.wrap(c, w, break_on_hyphens=False) or [""]
            for c, w in zip(r, widths, strict=True)
        ]
        for line in range(max(len(c) for c in cells)):
            parts = [
                (c[line] if line < len(c) else "").ljust(w)
                for c, w in zip(cells, widths, strict=True)
            ]
            out.append((indent + "  ".join(parts)).rstrip())
        if k == 0:
            out.append(indent + "  ".join("─" * w for w in widths))
    return out


def _plain_table_parts(rows: list[list[str]], width: int) -> list[str]:
    """A table, in parts when it is too wide (see column_groups), each part and a blank line."""
    out: list[str] = []
    for cols in column_groups(rows, width - 2, gap=2, measure=len):  # indent 2, gap 2
        out += _plain_table([[r[j] if j < len(r) else "" for j in cols] for r in rows], width=width)
        out.append("")
    return out


def _wrap(text: str, width: int, first: str = "", rest: str = "") -> list[str]:
    """Plain lines of a marked-up paragraph: the markup dropped, code spans never broken."""
    body = lines_of(text, max(10, width - max(len(first), len(rest))))
    return [(first if k == 0 else rest) + _plain_inline(line) for k, line in enumerate(body)]


def render_plain(lesson: Lesson, lang: str, width: int | None = None) -> str:
    """The lesson as plain text (no colours, no rich)."""
    width = width or _width()
    values = lesson.values()
    out: list[str] = []
    for b in parse(lesson.text(lang)):
        if b.kind == "title":  # in lines between words, as a paragraph, underlined
            lines = _wrap(fill_values(b.text, values, lesson, lang), width)
            out += [*lines, "═" * max(map(len, lines)), ""]
        elif b.kind == "heading":
            t = _plain_inline(fill_values(b.text, values, lesson, lang))
            out += ["", t, "─" * min(width, len(t)), ""]
        elif b.kind == "subheading":
            out += [_plain_inline(fill_values(b.text, values, lesson, lang)), ""]
        elif b.kind == "para":
            out += _wrap(fill_values(b.text, values, lesson, lang), width) + [""]
        elif b.kind == "quote":
            out += _wrap(fill_values(b.text, values, lesson, lang), width, "  │ ", "  │ ") + [""]
        elif b.kind == "list":
            for k, item in enumerate(b.items, 1):
                mark = f"{k}. " if b.info.get("ordered") else "• "
                out += _wrap(
                    fill_values(item, values, lesson, lang),
                    width,
                    "  " + mark,
                    "  " + " " * len(mark),
                )
            out.append("")
        elif b.kind == "table":
            rows = [
                [_plain_inline(fill_values(c, values, lesson, lang)) for c in r] for r in b.items
            ]
            out += _plain_table_parts(rows, width)
        elif b.kind == "math":
            out += [
                "    " + line for line in fill_values(b.text, values, lesson, lang).split("\n")
            ] + [""]
        elif b.kind == "code":
            out += ["    " + line for line in fill_values(b.text, values, lesson).split("\n")] + [
                ""
            ]
        elif b.kind == "placeholder":
            out += _plain_placeholder(b, lesson, lang, width) + [""]
    while out and not out[-1]:
        out.pop()
    return "\n".join(out) + "\n"


def _plain_placeholder(b: Block, lesson: Lesson, lang: str, width: int) -> list[str]:
    kind, arg = b.info["kind"], b.info["arg"]
    if kind == "table":
        header, rows = comparison_table(arg, lang)
        return _plain_table_parts([header, *rows], width)[:-1]
    if kind == "demo":
        return _wrap(demo_line(arg, lang), width, "▶ ", "  ")
    if kind == "exercises":
        out = []
        for line in exercise_lines(lesson.number, lang):
            out += _wrap(line, width, "  • ", "    ")
        return out
    raise CourseError(f"lesson {lesson.name}: unknown placeholder {b.text}; see lessons/FORMAT.md")


# --------------------------------------------------------------------------- rich


def _fits(block: str, room: int) -> bool:
    """Whether every line of a code or formula block fits in ``room`` terminal cells."""
    from rich.cells import cell_len

    return all(cell_len(line) <= room for line in block.split("\n"))


def _code_style(line: str) -> str:
    if line.startswith("$ "):
        return "bold green"
    return "dim" if line.lstrip().startswith("#") else "green"


def _print_unwrapped(con, block: str, indent: str, style) -> None:
    """A code or formula block too wide for a box: each line whole, never broken by us.

    A line broken inside a box is no longer code (the copy holds │ and a newline in the
    middle of a call); a long line left whole is wrapped by the terminal, and copies whole.
    """
    from rich.text import Text

    for line in block.split("\n"):
        con.print(Text(indent + line, style=style(line)), soft_wrap=True)
    con.print()


def _rich_inline(text: str, base: str = ""):
    from rich.text import Text

    t = Text(style=base)
    pos = 0
    for m in _INLINE.finditer(text):
        t.append(text[pos : m.start()])
        s = m.group(0)
        if s.startswith("**"):
            t.append(s[2:-2], style="bold")
        elif s.startswith("`"):
            t.append(s[1:-1], style="bold green")
        else:
            t.append(s[1:-1], style="italic")
        pos = m.end()
    t.append(text[pos:])
    return t


def _rich_table(rows: list[list[str]], room: int):
    from rich import box
    from rich.cells import cell_len
    from rich.table import Table

    table = Table(
        box=box.SIMPLE_HEAVY, show_header=True, header_style="bold", pad_edge=False, show_edge=False
    )
    n = max(len(r) for r in rows)
    widths = fit_widths(rows, room, gap=3, measure=cell_len) or [None] * n
    for j, h in enumerate(rows[0] + [""] * (n - len(rows[0]))):
        table.add_column(_rich_inline(h), style="cyan" if j == 0 else None, width=widths[j])
    for r in rows[1:]:
        table.add_row(*[_rich_inline(c) for c in r + [""] * (n - len(r))])
    return table


def fit_widths(rows: list[list[str]], room: int, gap: int, measure=len) -> list[int] | None:
    """Column widths that fit ``room`` with every word whole, or None when the table fits as it is.

    rich shrinks a table that is too wide by narrowing its widest columns evenly, which can
    leave a narrow column below its longest word ("1.…", or a cell cut off at the right
    edge) while a wide one keeps room to spare; these widths start from each column's
    longest word and share what is left by what each column would still like to have (after
    first widening the header's columns until it takes 1, 2, … lines, or not), or narrow the
    widest column until the table fits: the share that makes the shortest table wins, then the
    one with the lowest header (a share by wish alone left lesson 12's "В конце, °" on three
    lines at 120 columns beside room to spare).
    """
    n = max(len(r) for r in rows)
    need = longest_words(rows, measure)
    natural = [
        max([need[j], *(measure(_plain_inline(r[j])) for r in rows if j < len(r))])
        for j in range(n)
    ]
    if sum(natural) + gap * (n - 1) <= room:
        return None
    cells = [[_plain_inline(c) for c in r] for r in rows]

    def share(start: list[int]) -> list[int]:
        widths = list(start)
        spare = room - sum(widths) - gap * (n - 1)
        while spare > 0:
            j = max(range(n), key=lambda k: natural[k] - widths[k])
            if natural[j] <= widths[j]:
                break
            widths[j] += 1
            spare -= 1
        return widths

    def narrowed() -> list[int]:  # the widest column narrowed, one cell at a time
        widths = list(natural)
        while sum(widths) + gap * (n - 1) > room:
            wider = [j for j in range(n) if widths[j] > need[j]]
            if not wider:
                break
            widths[max(wider, key=lambda j: widths[j])] -= 1
        return widths

    def height(row: list[str], widths: list[int]) -> int:
        return max(
            len(lines_of(c, w, measure, markup=False)) for c, w in zip(row, widths, strict=False)
        )

    candidates = [share(need), narrowed()]
    for lines in range(1, height(cells[0], need)):
        start = [_narrowest(h, lines, need[j], measure) for j, h in enumerate(cells[0])]
        start += need[len(start) :]
        if sum(start) + gap * (n - 1) <= room:
            candidates.append(share(start))
    return min(candidates, key=lambda w: (sum(height(r, w) for r in cells), height(cells[0], w)))


def _narrowest(text: str, lines: int, start: int, measure=len) -> int:
    """The least width from ``start`` up at which ``text`` takes at most ``lines`` lines."""
    width = start
    while len(lines_of(text, width, measure, markup=False)) > lines:
        width += 1
    return width


def longest_words(rows: list[list[str]], measure=len) -> list[int]:
    """Per column, the width of its longest word (header included); rich measures in cells."""
    n = max(len(r) for r in rows)
    return [
        max(
            (measure(w) for r in rows if j < len(r) for w in _plain_inline(r[j]).split()), default=1
        )
        for j in range(n)
    ]


def column_groups(rows: list[list[str]], room: int, gap: int = 3, measure=len) -> list[list[int]]:
    """Columns of a table in groups that each fit ``room`` cells with no word cut to "…".

    A table fits when every column is at least as wide as its longest word (rich wraps at
    spaces and cuts only a word longer than its column). One too wide for the terminal is
    printed in parts, as R and pandas print a wide frame: the first column (the row names)
    and as many further columns as fit, then the next ones.
    """
    n = max(len(r) for r in rows)
    need = longest_words(rows, measure)

    def width(cols: list[int]) -> int:
        return sum(need[j] for j in cols) + gap * (len(cols) - 1)

    if width(list(range(n))) <= room or n < 3:
        return [list(range(n))]
    groups, cur = [], [0]
    for j in range(1, n):
        if len(cur) > 1 and width([*cur, j]) > room:
            groups.append(cur)
            cur = [0]
        cur.append(j)
    return [*groups, cur]


def _print_rich_table(con, rows: list[list[str]], width: int) -> None:
    from rich.cells import cell_len
    from rich.padding import Padding

    # indented by 2; a column's padding on both sides and the divider make a gap of 3
    for cols in column_groups(rows, width - 2, gap=3, measure=cell_len):
        part = [[r[j] if j < len(r) else "" for j in cols] for r in rows]
        con.print(Padding(_rich_table(part, width - 2), (0, 0, 1, 2), expand=False))


def _rich_items(items, ordered: bool):
    from rich.table import Table

    grid = Table.grid(padding=(0, 1))
    grid.add_column(justify="right", no_wrap=True)
    grid.add_column()
    for k, item in enumerate(items, 1):
        grid.add_row(f"{k}." if ordered else "•", item)
    return grid


def render_rich(lesson: Lesson, lang: str, width: int | None = None, color: bool = True) -> str:
    """The lesson as text with ANSI colours (rich), ready to print or page."""
    import io

    from rich import box
    from rich.cells import cell_len
    from rich.console import Console
    from rich.padding import Padding
    from rich.panel import Panel
    from rich.rule import Rule
    from rich.text import Text

    width = width or _width()
    buf = io.StringIO()
    con = Console(
        file=buf,
        width=width,
        force_terminal=color,
        color_system="standard" if color else None,
        no_color=not color,
        highlight=False,
        emoji=False,
        markup=False,
    )
    values = lesson.values()

    def inline(s: str, base: str = ""):
        return _rich_inline(fill_values(s, values, lesson, lang), base)

    def wrapped(s: str, room: int, base: str = "", filled: bool = False):
        """Text already broken into lines that keep code spans whole (see lines_of); rich
        leaves a line that fits as it is, and folds only a span longer than a line."""
        text = s if filled else fill_values(s, values, lesson, lang)
        return _rich_inline("\n".join(lines_of(text, room, cell_len)), base)

    for b in parse(lesson.text(lang)):
        if b.kind == "title":
            con.print(
                Panel(inline(b.text, "bold"), box=box.DOUBLE, style="bold magenta", expand=True)
            )
        elif b.kind == "heading":
            con.print()
            con.print(Rule(inline(b.text, "bold yellow"), align="left", style="yellow"))
        elif b.kind == "subheading":
            con.print(inline(b.text, "bold underline"))
        elif b.kind == "para":  # soft: a span longer than a line is left whole for the terminal
            con.print(wrapped(b.text, width), soft_wrap=True)
            con.print()
        elif b.kind == "quote":  # the panel's borders and padding take 4
            con.print(
                Panel(
                    wrapped(b.text, width - 4, "italic"),
                    box=box.MINIMAL,
                    border_style="dim",
                    expand=True,
                )
            )
        elif b.kind == "list":
            ordered = b.info.get("ordered", False)
            room = width - 3 - (len(f"{len(b.items)}.") if ordered else 1)  # indent 2, gap 1
            con.print(
                Padding(
                    _rich_items([wrapped(s, room) for s in b.items], ordered),
                    (0, 0, 1, 2),
                    expand=False,
                )
            )
        elif b.kind == "table":
            rows = [[fill_values(c, values, lesson, lang) for c in r] for r in b.items]
            _print_rich_table(con, rows, width)
        elif b.kind == "math":
            formula = fill_values(b.text, values, lesson, lang)
            if _fits(formula, width - 8):  # indent 4, borders 2, padding 2
                con.print(
                    Padding(
                        Panel(
                            Text(formula, style="bold cyan"),
                            box=box.ROUNDED,
                            border_style="blue",
                            expand=False,
                        ),
                        (0, 0, 1, 4),
                        expand=False,
                    )
                )
            else:
                _print_unwrapped(con, formula, "    ", lambda line: "bold cyan")
        elif b.kind == "code":
            code = fill_values(b.text, values, lesson)
            label = b.info.get("lang") or ""
            if not _fits(code, width - 6):  # indent 2, borders 2, padding 2
                if label:
                    con.print(Text("  " + label, style="dim"))
                _print_unwrapped(con, code, "  ", _code_style)
                continue
            text = Text()
            for line in code.split("\n"):
                text.append(line + "\n", style=_code_style(line))
            text.rstrip()
            con.print(
                Padding(
                    Panel(
                        text,
                        box=box.ROUNDED,
                        title=label,
                        title_align="left",
                        border_style="dim",
                        expand=False,
                    ),
                    (0, 0, 1, 2),
                    expand=False,
                )
            )
        elif b.kind == "placeholder":
            kind, arg = b.info["kind"], b.info["arg"]
            if kind == "table":
                header, rows = comparison_table(arg, lang)
                _print_rich_table(con, [header, *rows], width)
            elif kind == "demo":
                con.print(
                    wrapped("▶ " + demo_line(arg, lang), width, "magenta", filled=True),
                    soft_wrap=True,
                )
                con.print()
            elif kind == "exercises":
                items = [
                    wrapped(x, width - 4, filled=True) for x in exercise_lines(lesson.number, lang)
                ]
                con.print(Padding(_rich_items(items, False), (0, 0, 1, 2), expand=False))
            else:
                raise CourseError(
                    f"lesson {lesson.name}: unknown placeholder {b.text}; see lessons/FORMAT.md"
                )
    return buf.getvalue()


# --------------------------------------------------------------------------- output


def _width() -> int:
    return max(40, min(MAX_WIDTH, shutil.get_terminal_size((MAX_WIDTH, 24)).columns))


def render(lesson: Lesson, lang: str, plain: bool = False, width: int | None = None) -> str:
    """Plain text or rich text (colours only when stdout is a terminal and NO_COLOR is unset)."""
    if plain:
        return render_plain(lesson, lang, width)
    color = sys.stdout.isatty() and not os.environ.get("NO_COLOR")
    return render_rich(lesson, lang, width, color=color)


def show(text: str, pager: bool = True) -> None:
    """Print, through a pager only when stdout is a terminal and the text is taller than it."""
    height = shutil.get_terminal_size((80, 24)).lines
    if pager and sys.stdout.isatty() and text.count("\n") > height - 1:
        if _page(text):
            return
    try:
        sys.stdout.write(text)
    except UnicodeEncodeError:  # a console that cannot show µ, ², Cyrillic: replace, do not crash
        encoding = sys.stdout.encoding or "ascii"
        sys.stdout.write(text.encode(encoding, errors="replace").decode(encoding))
    sys.stdout.flush()


def _page(text: str) -> bool:
    """Pipe the text through $PAGER (default ``less -R``, which keeps the colours). False if none works."""
    import shlex
    import subprocess

    cmd = os.environ.get("PAGER") or (
        "less -R" if shutil.which("less") else "more" if shutil.which("more") else ""
    )
    if not cmd:
        return False
    env = dict(os.environ)
    if "R" not in env.get("LESS", ""):  # less must pass the colour codes through
        env["LESS"] = (env.get("LESS", "") + " -R").strip()
    encoding = sys.stdout.encoding or "utf-8"
    if encoding.lower().replace("-", "") == "utf8" and not env.get("LESSCHARSET"):
        # say what the bytes are: under a locale that is named but not installed (LANG=ru_RU.UTF-8
        # in a container) less falls back to ASCII and shows Cyrillic as <D0><A3>
        env["LESSCHARSET"] = "utf-8"
    try:
        proc = subprocess.Popen(shlex.split(cmd), stdin=subprocess.PIPE, env=env)
        try:
            proc.communicate(text.encode(encoding, errors="replace"))
        except (BrokenPipeError, KeyboardInterrupt):
            pass
        proc.wait()
        return True
    except OSError:
        return False
