"""Figures of sensor signals: any recording against time, and the demos of lessons 0 and 2–5.

Every figure has a title and labelled axes with units, in English or Russian.
"""

from __future__ import annotations

import numpy as np

from imukit.plots.common import pyplot
from imukit.units import DISPLAY_UNITS, from_si, pretty

_NAMES = {
    "acc": ("accelerometer", "акселерометр"),
    "gyr": ("gyroscope", "гироскоп"),
    "mag": ("magnetometer", "магнитометр"),
    "pressure": ("pressure", "давление"),
    "temp": ("temperature", "температура"),
}
_UNITS_RU = {"mg": "mg", "deg/s": "°/с", "uT": "мкТл", "hPa": "гПа", "C": "°C", "g": "g"}
_MAX_POINTS = 20_000


def _t(lang: str) -> str:
    return "время, с" if lang == "ru" else "time, s"


def unit_label(unit: str, lang: str) -> str:
    """A display unit as printed on an axis, in the figure's language."""
    return _UNITS_RU.get(unit, pretty(unit)) if lang == "ru" else pretty(unit)


def recording_figure(rec, title: str = "", lang: str = "en", channels=None):
    """Every channel of a Recording against time, one panel each, in display units."""
    plt = pyplot()
    chans = [c for c in (channels or rec.channels) if getattr(rec, c, None) is not None]
    if not chans:
        from imukit.errors import DataFormatError

        raise DataFormatError("the recording has no channels to draw")
    fig, axes = plt.subplots(len(chans), 1, sharex=True, figsize=(9, 1.9 + 1.7 * len(chans)))
    axes = np.atleast_1d(axes)
    step = max(1, len(rec) // _MAX_POINTS)
    # a NaN after each segment's last sample, so no line is drawn across a gap or a reset
    picks = np.arange(0, len(rec), step)
    ends = np.searchsorted(picks, [s.start for s in rec.segments()[1:]])
    t = np.insert(rec.t[picks], ends, np.nan)
    for ax, ch in zip(axes, chans, strict=True):
        unit = DISPLAY_UNITS[ch]
        v = from_si(getattr(rec, ch)[picks], unit)
        v = np.insert(v, ends, np.nan, axis=0)
        if v.ndim == 2:
            for k, axis in enumerate("xyz"):
                ax.plot(t, v[:, k], lw=0.8, label=axis)
            ax.legend(loc="upper right", fontsize=8, ncol=3)
        else:
            ax.plot(t, v, lw=0.8, color="C3")
            ax.ticklabel_format(axis="y", useOffset=False)
        name = _NAMES[ch][1 if lang == "ru" else 0]
        ax.set_ylabel(f"{name}, {unit_label(unit, lang)}")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel(_t(lang))
    source = rec.meta.get("source")
    head = title or ("Запись" if lang == "ru" else "Recording")
    fig.suptitle(f"{head} ({source})" if source else head)
    fig.tight_layout()
    return fig


def _title(name: str, lang: str) -> str:
    from imukit.plots.registry import get

    return get(name).title(lang)


def signals(lang: str = "en"):
    """Lesson 0: a foot-mounted 9-axis IMU and a barometer climbing stairs."""
    from imukit.sim import simulate, stairs

    rec, _ = simulate(stairs(floors=1, rest=3.0), "course", rate_hz=100.0, rng=1)
    fig = recording_figure(rec, lang=lang)
    fig.suptitle(_title("signals", lang))
    fig.tight_layout()
    return fig


def accel(lang: str = "en"):
    """Lesson 2: the accelerometer resting on its six faces reads ±1 g on each axis in turn."""
    from imukit.sensors.presets import imu
    from imukit.sim import simulate, six_position

    rec, truth = simulate(six_position(dwell=6.0, transition=3.0), imu("course"), rng=2)
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(9, 4))
    v = from_si(rec.acc, "g")
    for k, axis in enumerate("xyz"):
        ax.plot(rec.t, v[:, k], lw=0.8, label=axis)
    for s in truth.segments_of("static"):
        ax.axvspan(s.t0, s.t1, color="0.92", zorder=0)
        ax.text((s.t0 + s.t1) / 2, 1.2, s.label, ha="center", fontsize=9)
    ax.set_ylim(-1.4, 1.4)
    ax.set_xlabel(_t(lang))
    ax.set_ylabel("ускорение, g" if lang == "ru" else "specific force, g")
    ax.legend(loc="lower right", ncol=3)
    ax.grid(alpha=0.3)
    ax.set_title(_title("accel", lang))
    fig.tight_layout()
    return fig


def gyro(lang: str = "en"):
    """Lesson 3: the gyroscope on a turntable, and the angle its rate integrates to."""
    from imukit.sensors.presets import imu
    from imukit.sim import simulate, turntable

    rec, truth = simulate(turntable(angle_deg=360.0, rate_dps=90.0, rest=3.0), imu("course"), rng=3)
    plt = pyplot()
    fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(9, 6))
    w = from_si(rec.gyr, "deg/s")
    # the zero offset, measured in the first rest, is removed before integrating
    first = truth.segments_of("static")[0]
    bias = w[truth.mask(first, margin=0.5)].mean(axis=0)
    ang = np.cumsum(w - bias, axis=0) / rec.sample_rate
    for k, axis in enumerate("xyz"):
        a1.plot(rec.t, w[:, k], lw=0.8, label=axis)
        a2.plot(rec.t, ang[:, k], lw=0.9, label=axis)
    a1.set_ylabel("угловая скорость, °/с" if lang == "ru" else "rate, °/s")
    a2.set_ylabel("угол (без смещения), °" if lang == "ru" else "angle, offset removed, °")
    a2.set_xlabel(_t(lang))
    for a in (a1, a2):
        a.grid(alpha=0.3)
        a.legend(loc="upper right", ncol=3, fontsize=8)
    a1.set_title(_title("gyro", lang))
    fig.tight_layout()
    return fig


def mag(lang: str = "en"):
    """Lesson 4: magnetometer samples while tumbling: a shifted, squashed sphere (hard/soft iron)."""
    from imukit.sensors.presets import imu
    from imukit.sim import simulate, tumble

    rec, truth = simulate(tumble(60.0), imu("course"), rate_hz=50.0, rng=4)
    plt = pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(11, 4))
    u = "мкТл" if lang == "ru" else "µT"
    for ax, (i, j) in zip(axes, ((0, 1), (1, 2), (0, 2)), strict=True):
        ax.plot(
            truth.mag[:, i],
            truth.mag[:, j],
            ".",
            ms=1.5,
            color="0.6",
            label="truth" if lang != "ru" else "истина",
        )
        ax.plot(
            rec.mag[:, i],
            rec.mag[:, j],
            ".",
            ms=1.5,
            color="C0",
            label="sensor" if lang != "ru" else "датчик",
        )
        ax.set_xlabel(f"{'xyz'[i]}, {u}")
        ax.set_ylabel(f"{'xyz'[j]}, {u}")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8, markerscale=6)
    fig.suptitle(_title("mag", lang))
    fig.tight_layout()
    return fig


def errors(lang: str = "en"):
    """Lesson 5: one systematic error at a time on the x-axis reading of a slow ±2 g sweep."""
    from imukit.sensors.models import TriadModel
    from imukit.units import G0

    plt = pyplot()
    t = np.linspace(0.0, 10.0, 1001)
    x = 2 * G0 * np.sin(2 * np.pi * t / 10.0)
    true = np.column_stack([x, 0.5 * G0 * np.cos(2 * np.pi * t / 10.0), np.full_like(t, G0)])
    temp = 25.0 + 4.0 * t
    cases = [
        ("offset 80 mg", "смещение нуля 80 mg", TriadModel(offset=[0.08 * G0, 0, 0])),
        (
            "scale error 5 %",
            "погрешность чувствительности 5 %",
            TriadModel(scale_error=[0.05, 0, 0]),
        ),
        (
            "non-linearity 2 % FS",
            "нелинейность 2 % ПШ",
            TriadModel(
                nonlin_quadratic=[0.01 / (2 * G0), 0, 0], nonlin_cubic=[0.01 / (2 * G0) ** 2, 0, 0]
            ),
        ),
        (
            "cross-axis 2 %",
            "межосевая чувствительность 2 %",
            TriadModel(cross_axis=[[0, 0.02, 0.02], [0, 0, 0], [0, 0, 0]]),
        ),
        (
            "case misalignment 0.5 % (0.29°)",
            "перекос относительно корпуса 0,5 % (0,29°)",
            # the lecture's ~0.5 % is the cross-coupling sin(angle), i.e. 0.005 rad
            TriadModel(alignment=[0, 0.005, 0.005]),
        ),
        (
            "offset 1 mg/°C, +40 °C",
            "смещение 1 mg/°C, +40 °C",
            TriadModel(offset_tc=[1e-3 * G0, 0, 0]),
        ),
    ]
    fig, ax = plt.subplots(figsize=(11, 5))
    for en, ru, model in cases:
        y = model.measure(true, 0.01, rng=0, temp=temp)
        ax.plot(t, from_si(y[:, 0] - x, "mg"), lw=1.2, label=ru if lang == "ru" else en)
    ax.set_xlabel(_t(lang))
    ax.set_ylabel("ошибка по оси x, mg" if lang == "ru" else "error on x, mg")
    # outside the axes: inside, it would hide the 80 mg offset line and the scale-error peak
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.grid(alpha=0.3)
    ax.set_title(_title("errors", lang))
    fig.tight_layout()
    return fig
