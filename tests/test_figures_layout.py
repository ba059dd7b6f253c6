"""How a figure uses a projected slide, measured on the laid-out figure (Agg, low dpi: the
geometry in inches does not depend on it).

The demos themselves simulate their recordings; here the same drawing functions get small
synthetic inputs, so each check costs a fraction of a second. test_figures.py saves every demo.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

SLIDE = (13.33, 7.5)  # 16:9
OLD_SLIDE = (10.0, 7.5)  # 4:3
DPI = 40


def _finish(fig, lang, size):
    from imukit.plots import style

    style.configure(size=size, dpi=DPI)
    try:
        style.apply(fig, lang)  # ends laid out, as drawn (fixed-aspect boxes too)
    finally:
        style.configure()
    return fig, fig.canvas.get_renderer()


def _close(fig):
    import matplotlib.pyplot as plt

    plt.close(fig)


# --------------------------------------------------------------------------- the three views


@pytest.fixture(scope="module", params=[("en", SLIDE), ("ru", OLD_SLIDE)])
def mag_figure(request):
    """The hard_soft_iron demo's drawing (calibrate mag --plot's too) of a tilted, shifted
    ellipsoid of 300 samples, as a 55 µT field in a board with hard and soft iron draws it."""
    from imukit.calib.mag import fit_mag
    from imukit.plots.calib import plot_mag

    lang, size = request.param
    rng = np.random.default_rng(8)
    u = rng.normal(size=(300, 3))
    u /= np.linalg.norm(u, axis=1)[:, None]
    soft = np.array([[1.2, 0.1, 0.0], [0.1, 0.9, 0.05], [0.0, 0.05, 1.1]])
    m = 55.0 * u @ soft.T + [20.0, -15.0, 35.0] + rng.normal(0.0, 0.3, (300, 3))
    fig = plot_mag(m, fit_mag(m, "ellipsoid", field_ut=55.0), lang)
    yield _finish(fig, lang, size)
    _close(fig)


def test_the_three_views_fill_the_slide(mag_figure):
    """A row of three squares left two thirds of a 16:9 slide blank (the panels were 32 % of
    it); one large view and two half its size beside it take 39 %, 46 % of a 4:3 one."""
    fig, renderer = mag_figure
    area = fig.bbox.width * fig.bbox.height
    panels = sum(
        ax.get_window_extent(renderer).width * ax.get_window_extent(renderer).height
        for ax in fig.axes
    )
    assert panels / area > 0.36


def test_the_views_keep_equal_scales(mag_figure):
    """A circle stays a circle: as many µT per pixel across as up, in every panel."""
    fig, renderer = mag_figure
    for ax in fig.axes:
        box = ax.get_window_extent(renderer)
        (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
        assert (x1 - x0) / box.width == pytest.approx((y1 - y0) / box.height, rel=0.01)


def test_the_key_stays_inside_the_figure_and_off_the_panels(mag_figure):
    """The figure's key (raw, calibrated, |B|, the offset) above the panels: on a 4:3 slide its
    one row of Russian entries was wider than the figure and lost its first entry."""
    fig, renderer = mag_figure
    (leg,) = fig.legends
    bb = leg.get_window_extent(renderer)
    assert bb.x0 >= 0 and bb.x1 <= fig.bbox.width and bb.y1 <= fig.bbox.height
    for ax in fig.axes:
        assert not bb.overlaps(ax.get_window_extent(renderer))
        assert not bb.overlaps(ax.title.get_window_extent(renderer))
    title = fig._suptitle.get_window_extent(renderer)
    assert not bb.overlaps(title)


# --------------------------------------------------------------------------- values on bars

# the six_position demo's |a| − g per face before and after its fit, mg
BEFORE = [95.9, -3.5, 67.6, 6.4, -63.6, 16.7]
AFTER = [0.095, -0.097, 0.105, -0.107, -0.103, 0.101]


@pytest.fixture(scope="module", params=[("ru", SLIDE), ("en", OLD_SLIDE)])
def bar_figure(request):
    """The six_position demo's lower row: |a| − g on each face before and after, side by side,
    the values written on the bars (imukit.plots.calib._bars)."""
    from imukit.plots.calib import _bars
    from imukit.plots.common import pyplot

    lang, size = request.param
    plt = pyplot(headless=True)
    fig = plt.figure(figsize=SLIDE)
    gs = fig.add_gridspec(2, 2, height_ratios=[1, 1.2])
    fig.add_subplot(gs[0, :]).plot([0, 80], [0, 1])
    before, after = fig.add_subplot(gs[1, 0]), fig.add_subplot(gs[1, 1])
    faces = ["+z", "−z", "+x", "−x", "+y", "−y"]
    _bars(before, faces, np.array(BEFORE), "C1", lang, 1)
    _bars(after, faces, np.array(AFTER), "C2", lang, 2)
    before.set_title("до: СКО 55,0 mg" if lang == "ru" else "before: RMS 55.0 mg", loc="left")
    after.set_title("после: СКО 0,101 mg" if lang == "ru" else "after: RMS 0.101 mg", loc="left")
    before.set_ylabel("|a| − g, mg")
    for ax in (before, after):
        ax.set_xlabel("грань вверх" if lang == "ru" else "face up")
    yield (*_finish(fig, lang, size), (before, after))
    _close(fig)


def _apart(a, b, renderer) -> float:
    """The clear space between two texts' boxes, in ems of the smaller (negative: they overlap)."""
    ba, bb = a.get_window_extent(renderer), b.get_window_extent(renderer)
    dx = max(bb.x0 - ba.x1, ba.x0 - bb.x1)
    dy = max(bb.y0 - ba.y1, ba.y0 - bb.y1)
    em = min(a.get_fontsize(), b.get_fontsize()) * a.figure.dpi / 72.0
    return max(dx, dy) / em


def test_values_on_bars_do_not_touch(bar_figure):
    """'−0,11' and '−0,10' on neighbouring bars were 0.2 em apart on a 16:9 slide (they read
    as one number) and overlapped on a 4:3 one: half an em at least now, in both languages."""
    fig, renderer, axes = bar_figure
    for ax in axes:
        assert len(ax.texts) == 6
        for a, b in itertools.combinations(ax.texts, 2):
            assert _apart(a, b, renderer) >= 0.49, (a.get_text(), b.get_text())


def test_values_stay_inside_their_panel(bar_figure):
    """The tallest bar's value ('95,9') reached out of the axes into the panel's title; each
    value is inside its axes by a third of an em now, clear of the title and the tick labels."""
    fig, renderer, axes = bar_figure
    for ax in axes:
        box = ax.get_window_extent(renderer)
        for t in ax.texts:
            bb = t.get_window_extent(renderer)
            margin = 0.3 * t.get_fontsize() * fig.dpi / 72.0
            assert box.x0 <= bb.x0 and bb.x1 <= box.x1, t.get_text()
            assert box.y0 + margin <= bb.y0 and bb.y1 <= box.y1 - margin, t.get_text()
            assert _apart(t, ax.title, renderer) > 0.25
            for tick in ax.get_xticklabels():
                assert _apart(t, tick, renderer) > 0.25


def test_each_value_is_at_its_own_bar(bar_figure):
    """Moved apart, a value is still centred over its bar, beyond its end, and says its number."""
    fig, renderer, axes = bar_figure
    for ax, values in zip(axes, (BEFORE, AFTER), strict=True):
        bars = sorted(ax.patches, key=lambda p: p.get_x())
        texts = sorted(ax.texts, key=lambda t: getattr(t, "xy", t.get_position())[0])
        for bar, t, v in zip(bars, texts, values, strict=True):
            bb, pb = t.get_window_extent(renderer), bar.get_window_extent(renderer)
            assert abs((bb.x0 + bb.x1) / 2 - (pb.x0 + pb.x1) / 2) < 1.0
            assert bb.y0 >= pb.y1 if v > 0 else bb.y1 <= pb.y0
            assert float(t.get_text().replace("−", "-").replace(",", ".")) == pytest.approx(
                v, abs=0.006
            )


def test_a_row_of_values_is_kept_apart_too():
    """gyro_cal's row of calibrated errors under the bars (``away=-1``): on a panel too narrow
    for them in one line every other one goes a line lower, and the y range grows to hold it."""
    from imukit.plots import style
    from imukit.plots.common import pyplot

    plt = pyplot(headless=True)
    fig, ax = plt.subplots(figsize=(4.0, 3.0))
    k = np.arange(6)
    ax.bar(k, [1.3, 1.4, -0.9, -0.9, 1.6, 1.7], 0.4)
    ax.set_ylim(-2.0, 2.0)
    style.value_labels(
        ax, k, np.full(6, -1.8), ["−0,04", "0,04", "−0,01", "0,01", "−0,06", "0,06"], away=-1
    )
    fig, renderer = _finish(fig, "ru", (4.0, 3.0))
    try:
        for a, b in itertools.combinations(ax.texts, 2):
            assert _apart(a, b, renderer) >= 0.49
        box = ax.get_window_extent(renderer)
        assert all(box.y0 < t.get_window_extent(renderer).y0 for t in ax.texts)
        assert ax.get_ylim()[0] < -2.0
    finally:
        _close(fig)


# --------------------------------------------------------------------------- long Russian text

DRIFT_KEY = [  # the drift demo's entries in Russian: the longest key of the demos
    "смещение 80 mg: ½·b·t²",
    "смещение 1,57 mg: 100 км за 1 ч",
    "ошибка наклона 1°: утечка g·sin θ",
    "смещение гироскопа 0,01 °/с: g·b·t³/6",
    "белый шум 400 µg/√Гц: σ·√(t³/3)",
]


def _lines_everywhere(ax, n):
    """n lines that cross every corner of the axes: no corner is free for a legend."""
    x = np.linspace(0.0, 1.0, 50)
    for k in range(n):
        ax.plot(x, np.where(k % 2, x, 1 - x) + 0.02 * k, label=DRIFT_KEY[k % len(DRIFT_KEY)])


def test_a_wide_key_goes_under_a_lone_panel():
    """Beside its axes (one column, on the right) the drift demo's Russian key left them a
    sixth of a 4:3 slide; under them, in the columns it has, they keep more than a third."""
    from imukit.plots.common import pyplot

    plt = pyplot(headless=True)
    fig, ax = plt.subplots(figsize=OLD_SLIDE)
    _lines_everywhere(ax, 5)
    ax.set_xlabel("время, с")
    ax.legend()
    fig, renderer = _finish(fig, "ru", OLD_SLIDE)
    try:
        box, leg = ax.get_window_extent(renderer), ax.get_legend().get_window_extent(renderer)
        assert leg.y1 < ax.xaxis.label.get_window_extent(renderer).y0  # under the axis label
        assert 0 <= leg.x0 and leg.x1 <= fig.bbox.width and leg.y0 >= 0
        assert box.width * box.height / (fig.bbox.width * fig.bbox.height) > 0.35
    finally:
        _close(fig)


def test_the_key_of_a_stacked_panel_stays_beside_it():
    """Under one of two stacked panels the key would take the height of both (the errors
    demo's input and its errors): it goes beside, as before."""
    from imukit.plots.common import pyplot

    plt = pyplot(headless=True)
    fig, (top, ax) = plt.subplots(2, 1, sharex=True, figsize=OLD_SLIDE)
    top.plot([0, 1], [0, 1])
    _lines_everywhere(ax, 5)
    ax.legend()
    fig, renderer = _finish(fig, "ru", OLD_SLIDE)
    try:
        leg = ax.get_legend().get_window_extent(renderer)
        assert leg.x0 >= ax.get_window_extent(renderer).x1
    finally:
        _close(fig)


def test_a_title_wider_than_the_figure_takes_two_lines():
    """The errors demo's Russian title ran off both sides of a 4:3 slide."""
    from imukit.plots.common import pyplot

    plt = pyplot(headless=True)
    fig, ax = plt.subplots(figsize=OLD_SLIDE)
    ax.plot([0, 1], [0, 1])
    title = "Как каждая систематическая погрешность искажает сигнал"
    fig.suptitle(title)
    fig, renderer = _finish(fig, "ru", OLD_SLIDE)
    try:
        bb = fig._suptitle.get_window_extent(renderer)
        assert 0 <= bb.x0 and bb.x1 <= fig.bbox.width and bb.y1 <= fig.bbox.height
        assert fig._suptitle.get_text().split() == title.split()  # nothing lost
        assert not bb.overlaps(ax.get_window_extent(renderer))
    finally:
        _close(fig)


def test_a_y_label_taller_than_its_panel_takes_more_lines():
    """fusion's two stacked panels on a 4:3 slide, under a key of six filters: the upper
    panel's Russian label, in two lines, was taller than the panel and met the lower one's."""
    from imukit.plots import style
    from imukit.plots.common import pyplot

    plt = pyplot(headless=True)
    fig, (a, b) = plt.subplots(2, 1, sharex=True, figsize=OLD_SLIDE)
    for ax in (a, b):
        ax.plot([0, 60], [0.1, 10])
    a.set_ylabel("ошибка ориентации\n(СКО за 1 с), °")
    b.set_ylabel("ошибка курса\n(СКО за 1 с), °")
    names = ["по наклону", "гироскоп", "комплементарный", "Махони", "Маджвик", "VQF"]
    handles = [plt.Line2D([], []) for _ in names]
    style.top_legend(fig, handles, [f"{n}: СКО 0,59°" for n in names], "Фильтры ориентации", 3)
    fig, renderer = _finish(fig, "ru", OLD_SLIDE)
    try:
        la, lb = (ax.yaxis.label.get_window_extent(renderer) for ax in (a, b))
        assert _apart(a.yaxis.label, b.yaxis.label, renderer) > 0.25
        for ax, lab in ((a, la), (b, lb)):
            assert lab.height <= ax.get_window_extent(renderer).height
        assert a.yaxis.label.get_text().split() == "ошибка ориентации (СКО за 1 с), °".split()
    finally:
        _close(fig)


def test_a_key_in_a_cell_of_its_own_stays_on_the_slide():
    """The zupt demo's key (two columns under its headline, in the cell below the position
    panel) ran off the right edge of a 4:3 slide; it moves left, into the free room under the
    panel's axis label."""
    from imukit.plots.common import pyplot

    plt = pyplot(headless=True)
    fig = plt.figure(figsize=SLIDE)
    gs = fig.add_gridspec(2, 2, height_ratios=[1.15, 1.0])
    track, t_ax, cell = (fig.add_subplot(g) for g in (gs[:, 0], gs[0, 1], gs[1, 1]))
    names = ["без коррекций", "истина", "с ZUPT", "опоры", "старт", "конец"]
    for k, name in enumerate(names):
        track.plot([0, 1], [k, k], label=name)
    t_ax.plot([0, 40], [0, 14])
    t_ax.set_ylabel("координата, м")
    cell.axis("off")
    head = (
        "опор: 41, пройдено 55,9 м;\nошибка конца по гориз.:\n0,12 м (0,22 %),\nпо высоте +0,08 м"
    )
    key = cell.legend(
        *track.get_legend_handles_labels(), title=head, loc="upper left", ncols=2, frameon=False
    )
    key._imukit_outside = True
    key.get_title().set_fontweight("bold")
    fig.tight_layout()  # as the demo lays itself out before apply
    fig, renderer = _finish(fig, "ru", OLD_SLIDE)
    try:
        bb = key.get_window_extent(renderer)
        assert 0 <= bb.x0 and bb.x1 <= fig.bbox.width, (bb, fig.bbox)
        for ax in (track, t_ax):
            assert not bb.overlaps(ax.get_window_extent(renderer))
    finally:
        _close(fig)
