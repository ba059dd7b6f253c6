"""Lessons and figures as web pages: one self-contained page per lesson (for an LMS such as
Moodle) and the contact sheet of every demo figure (``imukit demo --all``).

A lesson page has no outside references: its CSS is inline, its demo figures are PNGs
embedded as data URIs, its formulas are the lesson's Unicode text (no MathJax to load),
its tables are HTML tables. Drawing the figures needs matplotlib; ``figures=False`` leaves
them out (the page then names the command that draws each one).
"""

from __future__ import annotations

import base64
import html
import io
import re

from imukit.course.lessons import Lesson, parse
from imukit.course.render import (
    comparison_table,
    demo_line,
    exercise_lines,
    fill_values,
)
from imukit.i18n import tr
from imukit.plots import style
from imukit.plots.common import pyplot
from imukit.plots.registry import draw, get

_CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,"DejaVu Sans",sans-serif;
max-width:60rem;margin:2rem auto;padding:0 1rem;line-height:1.55;color:#1a1a1a}
h1{border-bottom:3px solid #0072B2;padding-bottom:.3rem}h2{margin-top:2.2rem;color:#0b4f7a}
code{background:#f2f2f2;padding:0 .25em;border-radius:3px}
pre{background:#f6f8fa;padding:.8rem 1rem;overflow-x:auto;border-radius:6px}
pre.math{background:#eef5fb;border-left:4px solid #0072B2;font-size:1.1em;white-space:pre-wrap}
blockquote{border-left:4px solid #ccc;margin-left:0;padding-left:1rem;color:#444}
table{border-collapse:collapse;margin:1rem 0}th,td{border:1px solid #ccc;padding:.3rem .6rem}
th{background:#f2f2f2}figure{margin:1.5rem 0}figure img{max-width:100%;height:auto}
figcaption{color:#444;font-size:.95em}.demo{color:#7a1f5c}
.sheet{display:grid;grid-template-columns:repeat(auto-fill,minmax(22rem,1fr));gap:1.2rem}
.sheet figure{margin:0;border:1px solid #ddd;padding:.5rem;border-radius:6px}
"""
_INLINE = re.compile(r"(\*\*[^*]+\*\*|`[^`]+`|(?<![\w*])\*[^*\s][^*]*\*(?![\w*]))")


def _inline(text: str) -> str:
    """The lesson's inline markup (**bold**, *italic*, `code`) as escaped HTML."""
    out, pos = [], 0
    for m in _INLINE.finditer(text):
        out.append(html.escape(text[pos : m.start()]))
        s = m.group(0)
        if s.startswith("**"):
            out.append(f"<strong>{html.escape(s[2:-2])}</strong>")
        elif s.startswith("`"):
            out.append(f"<code>{html.escape(s[1:-1])}</code>")
        else:
            out.append(f"<em>{html.escape(s[1:-1])}</em>")
        pos = m.end()
    out.append(html.escape(text[pos:]))
    return "".join(out)


def _table(rows: list[list[str]]) -> str:
    head = "".join(f"<th>{_inline(c)}</th>" for c in rows[0])
    body = "".join(
        "<tr>" + "".join(f"<td>{_inline(c)}</td>" for c in r) + "</tr>" for r in rows[1:]
    )
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _page(title: str, body: str, lang: str) -> str:
    return (
        f'<!DOCTYPE html>\n<html lang="{lang}">\n<head>\n<meta charset="utf-8">\n'
        f'<meta name="viewport" content="width=device-width, initial-scale=1">\n'
        f"<title>{html.escape(title)}</title>\n<style>{_CSS}</style>\n</head>\n<body>\n"
        f"{body}\n</body>\n</html>\n"
    )


def figure_data_uri(name: str, lang: str) -> str:
    """The demo ``name`` drawn in the current look (imukit.plots.style) as a PNG data URI."""
    plt = pyplot(headless=True)
    fig = draw(name, lang=lang)
    style.apply(fig, lang)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=min(style.dpi(), 110))  # a page, not a print
    plt.close(fig)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")


def lesson_html(lesson: Lesson, lang: str, figures: bool = True) -> str:
    """The lesson as one self-contained HTML page (see the module docstring)."""
    values = lesson.values()
    parts: list[str] = []
    title = lesson.title(lang)

    def fill(s: str) -> str:
        return fill_values(s, values, lesson, lang)

    for b in parse(lesson.text(lang)):
        if b.kind == "title":
            title = fill(b.text)
            parts.append(f"<h1>{_inline(title)}</h1>")
        elif b.kind == "heading":
            anchor = f' id="{html.escape(b.info["id"])}"' if b.info.get("id") else ""
            parts.append(f"<h2{anchor}>{_inline(fill(b.text))}</h2>")
        elif b.kind == "subheading":
            parts.append(f"<h3>{_inline(fill(b.text))}</h3>")
        elif b.kind == "para":
            parts.append(f"<p>{_inline(fill(b.text))}</p>")
        elif b.kind == "quote":
            parts.append(f"<blockquote><p>{_inline(fill(b.text))}</p></blockquote>")
        elif b.kind == "list":
            tag = "ol" if b.info.get("ordered") else "ul"
            items = "".join(f"<li>{_inline(fill(i))}</li>" for i in b.items)
            parts.append(f"<{tag}>{items}</{tag}>")
        elif b.kind == "table":
            parts.append(_table([[fill(c) for c in r] for r in b.items]))
        elif b.kind == "math":
            parts.append(f'<pre class="math">{html.escape(fill(b.text))}</pre>')
        elif b.kind == "code":
            code = fill_values(b.text, values, lesson)  # Python needs the decimal point
            cls = f' class="language-{b.info["lang"]}"' if b.info.get("lang") else ""
            parts.append(f"<pre><code{cls}>{html.escape(code)}</code></pre>")
        elif b.kind == "placeholder":
            parts.append(_placeholder(b, lesson, lang, figures))
    return _page(title, "\n".join(parts), lang)


def _placeholder(b, lesson: Lesson, lang: str, figures: bool) -> str:
    kind, arg = b.info["kind"], b.info["arg"]
    if kind == "table":
        table = comparison_table(arg, lang)
        return _table([table[0], *table[1]]) if table is not None else ""
    if kind == "demo":
        caption = f'<figcaption class="demo">{_inline(demo_line(arg, lang))}</figcaption>'
        if not figures:
            return f"<figure>{caption}</figure>"
        alt = html.escape(get(arg).title(lang), quote=True)
        return f'<figure><img src="{figure_data_uri(arg, lang)}" alt="{alt}">{caption}</figure>'
    if kind == "exercises":
        items = "".join(f"<li>{_inline(s)}</li>" for s in exercise_lines(lesson.number, lang))
        return f"<ul>{items}</ul>"
    return ""


def contact_sheet(files: list, lang: str) -> str:
    """index.html showing every saved demo figure: [(Demo, file name), ...]."""
    head = tr("imukit demos", "Демонстрации imukit", lang)
    cells = []
    for d, name in files:
        lesson = tr(f"lesson {d.lesson}", f"урок {d.lesson}", lang)
        src = html.escape(name, quote=True)
        title = html.escape(d.title(lang))
        img = (
            f'<a href="{src}"><img src="{src}" alt="{title}"></a>'
            if not name.endswith(".pdf")
            else f'<a href="{src}">{src}</a>'
        )
        cells.append(
            f"<figure>{img}<figcaption><strong>{html.escape(d.name)}</strong> ({lesson}): "
            f"{title} — <code>imukit demo {html.escape(d.name)}</code></figcaption></figure>"
        )
    body = f'<h1>{head}</h1>\n<div class="sheet">\n' + "\n".join(cells) + "\n</div>"
    return _page(head, body, lang)
