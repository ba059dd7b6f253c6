"""Every demo in the registry draws a non-empty figure headless, in both languages."""

from __future__ import annotations

import importlib.util

import pytest

from imukit.course.lessons import find_lesson
from imukit.plots.registry import DEMOS

PNG = b"\x89PNG\r\n\x1a\n"


def _skip_unless_written(demo):
    module = demo.target.split(":")[0]
    if importlib.util.find_spec(module) is None:
        pytest.skip(f"demo {demo.name}: {module} is not written yet")


# The command's path is one for every demo, and tests/test_figures.py draws every demo in both
# languages with Agg and saves it: two demos (one English, one Russian) stay in the default run,
# every demo is a sweep (`pytest -m sweep`).
HEADLESS = {"accel", "gyro"}


@pytest.mark.slow
@pytest.mark.parametrize(
    "demo",
    [d if d.name in HEADLESS else pytest.param(d, marks=pytest.mark.sweep) for d in DEMOS],
    ids=[d.name for d in DEMOS],
)
def test_demo_writes_a_png_headless(demo, run_cli, tmp_path, monkeypatch):
    _skip_unless_written(demo)
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    out = tmp_path / f"{demo.name}.png"
    lang = "ru" if demo.lesson % 2 else "en"  # both languages across the set
    code, _, err = run_cli("demo", demo.name, "--save", str(out), "--lang", lang)
    assert code == 0, err
    data = out.read_bytes()
    assert data.startswith(PNG) and len(data) > 5000, f"{demo.name}: {len(data)} bytes"


def test_demo_without_save_and_without_a_screen_writes_a_file(run_cli, tmp_path, monkeypatch):
    demo = next((d for d in DEMOS if importlib.util.find_spec(d.target.split(":")[0])), None)
    if demo is None:
        pytest.skip("no demo module is written yet")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.chdir(tmp_path)
    code, _, err = run_cli("demo", demo.name)
    assert code == 0, err
    assert (tmp_path / f"{demo.name}.png").stat().st_size > 5000


def test_lesson_demo_draws_the_lessons_figures(run_cli, tmp_path, monkeypatch):
    demos = [d for d in DEMOS if d.lesson == 3]
    for d in demos:
        _skip_unless_written(d)
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.chdir(tmp_path)
    code, _, err = run_cli("lesson", "3", "--demo", "--lang", "ru")
    assert code == 0, err
    for d in demos:
        assert (tmp_path / f"{d.name}.png").stat().st_size > 5000


def test_svg_output(run_cli, tmp_path, monkeypatch):
    demo = next((d for d in DEMOS if importlib.util.find_spec(d.target.split(":")[0])), None)
    if demo is None:
        pytest.skip("no demo module is written yet")
    out = tmp_path / "fig.svg"
    code, _, err = run_cli("demo", demo.name, "--save", str(out))
    assert code == 0, err
    assert out.read_text(encoding="utf-8").lstrip().startswith(("<?xml", "<svg"))


@pytest.mark.slow
def test_the_zupt_demo_shows_the_walk_lesson_7_quotes():
    # the figure projected next to lesson 7 carries the numbers its text gives (it was a
    # shorter walk of its own: 25 stances, 33.3 m, next to the text's 41 and 55.9 m)
    from imukit.plots.noise import zupt

    values = find_lesson(7).values()
    fig = zupt("en")
    titles = " ".join(
        leg.get_title().get_text() for ax in fig.axes if (leg := ax.get_legend()) is not None
    )
    words = " ".join(titles.split())
    for key in ("walk_stances", "walk_path_m", "walk_zupt_m", "walk_pct"):
        assert values[key] in words, (key, values[key], words)


@pytest.mark.slow
def test_the_thermal_demo_is_lesson_10s_recording():
    # projected next to lesson 10, the figure names the T_ref its text quotes (it was its own
    # 2 °C/min ramp, seed 8: 20.2 °C beside the text's 20.3 °C)
    import matplotlib.pyplot as plt

    from imukit.plots.calib import thermal

    values = find_lesson(10).values()
    fig = thermal("en")
    try:
        titles = " ".join(t.get_text() for t in fig.findobj(plt.Text))
        assert f"{values['t_ref']} °C" in titles, titles
    finally:
        plt.close(fig)


@pytest.mark.slow
def test_the_six_position_demo_is_lesson_8s_try_it_recording(run_cli, tmp_path):
    # projected next to lesson 8, the figure's RMS before and after are those the student's
    # `imukit calibrate accel` prints (it was its own 6 s faces, seed 8: 55.1 and 0.077 mg
    # beside the command's 55.02 and 0.101 mg)
    import re

    import matplotlib.pyplot as plt

    from imukit.plots.calib import six_position

    code, _, err = run_cli(
        "simulate", "six_position", "--sensor", "course", "--seed", "1", "-o", tmp_path / "six.csv"
    )
    assert code == 0, err
    code, out, err = run_cli(
        "calibrate",
        "accel",
        tmp_path / "six.csv",
        "-o",
        tmp_path / "acc.json",
        "--latitude",
        "61.8",
        "--lang",
        "en",
    )
    assert code == 0, err
    before, after = re.search(r"before ([\d.]+) mg, after ([\d.]+) mg", out).groups()
    fig = six_position("en")
    try:
        titles = [ax.get_title(loc="left") for ax in fig.axes]
        assert f"RMS {float(before):.1f} mg" in titles[1], (titles, out)
        assert f"RMS {float(after):.3f} mg" in titles[2], (titles, out)
    finally:
        plt.close(fig)


@pytest.mark.slow
def test_the_gyro_cal_demo_is_lesson_9s_worked_example():
    # its bars are the turns lesson 9 quotes (it was 3 s rests, seed 8: +x 1.27° raw beside
    # the text's 91.309°)
    import matplotlib.pyplot as plt

    from imukit.plots.calib import gyro_cal

    v = find_lesson(9).values()
    fig = gyro_cal("en")
    try:
        ax = fig.axes[1]
        raw = [p.get_height() for p in ax.patches[: len(ax.patches) // 2]]
        assert f"{90.0 + raw[0]:.3f}" == v["theta_m_first"], raw
        assert f"{max(abs(r) for r in raw):.3f}" == v["worst_raw_deg"], raw
        after = max(abs(float(t.get_text().replace("−", "-"))) for t in ax.texts)
        assert f"{after:.2f}" == f"{float(v['worst_cal_deg']):.2f}"
    finally:
        plt.close(fig)
