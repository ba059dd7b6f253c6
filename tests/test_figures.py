"""The lecture-hall rules for every demo figure, read from what is saved.

Each demo is saved as SVG with its text kept as text; the smallest text must be at least
1/30 of the figure's height, and in Russian no number may carry a decimal point. No legend
box may cover a plotted point: the legend's display box is compared with every line's
points (and the segments between them), bars and scatter points, computed here
independently of imukit.plots.style.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

import pytest

from imukit.plots.registry import DEMOS

NAMES = [d.name for d in DEMOS]


def _saved_svg(name: str, lang: str, tmp_path, **style_kw):
    import matplotlib

    from imukit.plots import style
    from imukit.plots.common import finish
    from imukit.plots.registry import draw

    style.configure(**style_kw)
    try:
        with matplotlib.rc_context({"svg.fonttype": "none"}):
            fig = draw(name, lang=lang)
            path = finish(fig, tmp_path / f"{name}-{lang}.svg", lang=lang)
    finally:
        style.configure()
    return ET.parse(path).getroot()


def _texts(root):
    """(font size in pt, text) of every text element; the SVG's user unit is the point."""
    out = []
    for el in root.iter():
        if el.tag.endswith("text"):
            txt = "".join(el.itertext()).strip()
            m = re.search(r"font[^;]*?([\d.]+)px", el.get("style", ""))
            if txt and m:
                out.append((float(m.group(1)), txt))
    return out


def _height_pt(root) -> float:
    return float(re.match(r"[\d.]+", root.get("height")).group())


@pytest.mark.slow
@pytest.mark.parametrize("lang", ["en", "ru"])
@pytest.mark.parametrize("name", NAMES)
def test_demo_text_is_readable_from_the_back_row(name, lang, tmp_path):
    root = _saved_svg(name, lang, tmp_path)
    texts = _texts(root)
    assert texts, "the SVG has no text elements: was svg.fonttype 'none' honoured?"
    height = _height_pt(root)
    smallest = min(texts)
    assert smallest[0] >= height / 30, (
        f"{name} ({lang}): {smallest[1]!r} is {smallest[0]:.1f} pt on a {height:.0f} pt figure "
        f"(1/{height / smallest[0]:.0f}; a slide needs 1/30)"
    )
    if lang == "ru":
        pointed = [t for _, t in texts if re.search(r"\d\.\d", t)]
        assert not pointed, f"{name}: Russian numbers with a decimal point: {pointed[:5]}"
        latin = [t for _, t in texts if re.search(r"\d ?mg\b|мg|мкg|µT|°/s\b", t)]
        assert not latin, f"{name}: Latin unit symbols in a Russian figure: {latin[:5]}"


def _covered(fig) -> list[str]:
    import numpy as np

    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    bad = []
    for k, ax in enumerate(fig.axes):
        leg = ax.get_legend()
        if leg is None:
            continue
        bb = leg.get_window_extent(renderer)
        inside_axes = ax.get_window_extent(renderer)
        pts = []
        for line in ax.get_lines():
            xy = line.get_transform().transform(np.asarray(line.get_xydata(), dtype=float))
            xy = xy[np.all(np.isfinite(xy), axis=1)]
            if len(xy) > 1 and line.get_linestyle() not in ("None", "none", ""):
                # the segments too: a line may cross the box between two of its points
                t = np.linspace(0, 1, 8)[:-1]
                seg = xy[:-1, None, :] + (xy[1:] - xy[:-1])[:, None, :] * t[None, :, None]
                xy = np.vstack([seg.reshape(-1, 2), xy[-1:]])
            pts.append(xy)
        for cont in ax.containers:
            for patch in getattr(cont, "patches", []):
                p = patch.get_window_extent(renderer)
                pts.append(np.array([[p.x0, p.y0], [p.x1, p.y1], [p.x0, p.y1], [p.x1, p.y0]]))
        if not pts:
            continue
        p = np.concatenate(pts)
        inside = (
            (p[:, 0] > max(bb.x0, inside_axes.x0))
            & (p[:, 0] < min(bb.x1, inside_axes.x1))
            & (p[:, 1] > max(bb.y0, inside_axes.y0))
            & (p[:, 1] < min(bb.y1, inside_axes.y1))
        )
        if inside.any():
            bad.append(f"axes {k}: {int(inside.sum())} points under the legend")
    return bad


@pytest.mark.slow
@pytest.mark.parametrize("lang", ["en", "ru"])
@pytest.mark.parametrize("name", NAMES)
def test_no_legend_covers_the_data(name, lang):
    from imukit.plots import style
    from imukit.plots.registry import draw

    style.configure()
    fig = draw(name, lang=lang)
    style.apply(fig, lang)
    try:
        assert _covered(fig) == []
    finally:
        import matplotlib.pyplot as plt

        plt.close(fig)


def test_the_legend_check_can_fail():
    """A legend forced over a trace is caught by the check above."""
    import numpy as np

    from imukit.plots.common import pyplot

    plt = pyplot(headless=True)
    fig, ax = plt.subplots()
    x = np.linspace(0, 1, 50)
    ax.plot(x, np.full_like(x, 0.96), label="a line along the top")
    ax.set_ylim(0, 1)
    ax.legend(loc="upper center")
    assert _covered(fig)
    from imukit.plots import style

    style.apply(fig, "en")  # and the style moves it off the trace
    assert _covered(fig) == []
    plt.close(fig)


def test_size_and_dpi_give_the_exact_picture(tmp_path):
    import matplotlib.image as mpimg

    from imukit.plots import style
    from imukit.plots.common import finish, pyplot

    style.configure(size="8x4.5", dpi=100)
    try:
        plt = pyplot(headless=True)
        fig, ax = plt.subplots()
        ax.plot([0, 1], [0, 1])
        img = mpimg.imread(finish(fig, tmp_path / "f.png"))
    finally:
        style.configure()
    assert img.shape[:2] == (450, 800)


def test_paper_style_is_finer_than_projection(tmp_path):
    root_p = _saved_svg("altitude", "en", tmp_path, style="paper", size="7x4")
    root_s = _saved_svg("altitude", "en", tmp_path, size="7x4")
    assert min(_texts(root_p))[0] < min(_texts(root_s))[0]
    assert _height_pt(root_p) == pytest.approx(4 * 72)


@pytest.mark.parametrize("text", ["13x", "axb", "0x5", "-3x4", "1e9x2"])
def test_bad_size_is_one_clear_line(text):
    from imukit.errors import ImukitError
    from imukit.plots.style import parse_size

    with pytest.raises(ImukitError, match="--size"):
        parse_size(text)


def test_size_in_pixels_uses_the_dpi():
    from imukit.plots import style

    style.configure(dpi=100)
    try:
        assert style.parse_size("1920x1080px") == pytest.approx((19.2, 10.8))
    finally:
        style.configure()


def test_russian_ticks_have_decimal_commas():
    from imukit.plots.style import tick_formatter

    lin = tick_formatter("ru")
    lin.create_dummy_axis()
    lin.axis.set_view_interval(-0.5, 1.0)
    lin.set_locs([-0.5, 0.0, 0.5, 1.0])
    assert [lin(v) for v in (-0.5, 0.5, 1.0)] == ["−0,5", "0,5", "1,0"]
    log = tick_formatter("ru", log=True)
    assert [log(v) for v in (0.01, 1.0, 100.0, 1e-5, 1e6, 0.3)] == [
        "0,01",
        "1",
        "100",
        "10⁻⁵",
        "10⁶",
        "",
    ]
    assert tick_formatter("en", log=True)(0.1) == "0.1"
