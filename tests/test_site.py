"""Material for the course's site: ``lesson N --html`` (one self-contained page) and
``demo --all --save-dir`` (every figure and a contact sheet), in both languages."""

from __future__ import annotations

import base64
import re
from html.parser import HTMLParser

import pytest


class _Page(HTMLParser):
    def __init__(self):
        super().__init__()
        self.tags: list[str] = []
        self.refs: list[str] = []
        self.text: list[str] = []

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)
        for k, v in attrs:
            if k in ("src", "href") and v:
                self.refs.append(v)

    def handle_data(self, data):
        self.text.append(data)


def _parse(html: str) -> _Page:
    p = _Page()
    p.feed(html)
    return p


@pytest.mark.parametrize("lang", ["en", "ru"])
def test_lesson_page_keeps_formulas_tables_and_code(lang):
    from imukit.course.html import lesson_html
    from imukit.course.lessons import find_lesson

    page = _parse(lesson_html(find_lesson("6"), lang, figures=False))
    assert page.tags.count("table") >= 1 and "pre" in page.tags and "h2" in page.tags
    text = "".join(page.text)
    assert "σ²(τ)" in text  # a formula, as the lesson writes it
    assert not [r for r in page.refs if not r.startswith("data:")]  # nothing to fetch
    if lang == "ru":
        assert "Девиация Аллана" in text


@pytest.mark.slow
def test_lesson_page_embeds_its_figures(run_cli, tmp_path):
    out = tmp_path / "lesson.html"
    code, _, err = run_cli("lesson", "2", "--html", str(out), "--lang", "ru")
    assert code == 0, err
    html = out.read_text(encoding="utf-8")
    uris = re.findall(r'src="data:image/png;base64,([^"]+)"', html)
    assert uris and all(base64.b64decode(u)[:4] == b"\x89PNG" for u in uris)
    assert '<html lang="ru">' in html


def test_lesson_html_refuses_another_suffix(run_cli, tmp_path):
    code, _, err = run_cli("lesson", "2", "--html", str(tmp_path / "x.txt"))
    assert code == 1 and ".html" in err


@pytest.mark.slow
def test_demo_all_writes_every_figure_and_a_contact_sheet(run_cli, tmp_path, monkeypatch):
    from imukit.plots import registry

    monkeypatch.setattr(registry, "DEMOS", registry.DEMOS[:2])  # two are enough to prove it
    folder = tmp_path / "slides"
    code, _, err = run_cli("demo", "--all", "--save-dir", str(folder), "--lang", "ru")
    assert code == 0, err
    page = _parse((folder / "index.html").read_text(encoding="utf-8"))
    imgs = [r for r in page.refs if r.endswith(".png")]
    assert sorted(set(imgs)) == sorted(f"{d.name}.png" for d in registry.DEMOS[:2])
    assert all((folder / i).stat().st_size > 10_000 for i in imgs)


def test_demo_all_refuses_a_name_too(run_cli, tmp_path):
    code, _, err = run_cli("demo", "gyro", "--all", "--save-dir", str(tmp_path))
    assert code == 1 and "--save-dir" in err
