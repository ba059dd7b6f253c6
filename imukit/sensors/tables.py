"""The lecture's comparison tables, built from the presets (numpy-free, for the lessons).

``comparison("acc", ["adxl344", "bno055_acc"], "en")`` returns (header, rows) of strings.
"""

from __future__ import annotations

from imukit.errors import ImukitError
from imukit.i18n import SUPERSCRIPT, tr
from imukit.sensors.presets import CHIPS, chip
from imukit.sensors.specs import ChipSpec

_UNITS = {
    "baro": ("hPa", "гПа"),
    "acc": ("g", "g"),
    "gyr": ("°/s", "°/с"),
    "mag": ("µT", "мкТл"),
}

_UNIT_LINE = {
    "baro": ("hectopascals or millibars", "гектопаскали или миллибары"),
    "acc": ("m/s² or mg", "м/с² или mg"),
    "gyr": ("°/s or rad/s", "°/с или рад/с"),
    "mag": ("µT or G", "мкТл или Гс"),
}

# The lecture's default pairs for each table.
DEFAULT_CHIPS = {
    "baro": ["lps331ap", "bmp280"],
    "acc": ["adxl344", "bno055_acc"],
    "gyr": ["i3g4250d", "bno055_gyr"],
    "mag": ["ak09916c", "bno055_mag"],
}


def fmt_number(x: float) -> str:
    """A datasheet number as people write it: 0.004, 2.4·10⁻⁴, 1260, 0.061."""
    if x == 0:
        return "0"
    ax = abs(x)
    if ax < 1e-3:
        mant, exp = f"{x:.1e}".split("e")
        return f"{mant.rstrip('0').rstrip('.')}·10{str(int(exp)).translate(SUPERSCRIPT)}"
    if ax >= 100 or float(ax).is_integer():
        return f"{x:g}"
    return f"{x:.3g}"


def _pair(lo: float, hi: float, sep: str = "–") -> str:
    def f(x: float) -> str:
        return f"{x:g}" if abs(x) >= 1e-3 else fmt_number(x)

    return f"{f(lo)}{sep}{f(hi)}"


def _range(s: ChipSpec) -> str:
    if s.range_text:
        return s.range_text
    if s.range_lo == -s.range_hi:
        return f"±{fmt_number(s.range_hi)}"
    return _pair(s.range_lo, s.range_hi)


def _temp(lo: float, hi: float) -> str:
    return f"{lo:+g} … {hi:+g}".replace("-", "−")


def kinds() -> list[str]:
    """The kinds of sensor with tables: baro, acc, gyr, mag."""
    return list(_UNITS)


def chips_of(kind: str) -> list[str]:
    """Preset ids of one kind, in the order of CHIPS."""
    return [k for k, v in CHIPS.items() if v.kind == kind]


def comparison(
    kind: str, chips: list[str] | None = None, lang: str = "en"
) -> tuple[list[str], list[list[str]]]:
    """The comparison table of ``chips`` (preset ids) of one ``kind``, as strings.

    Rows: maker, unit, size, range, 1 LSB, accuracy (barometers), bits, data rate,
    supply voltage, current, operating temperature — the lecture's rows.
    """
    if kind not in _UNITS:
        raise ImukitError(
            f"unknown sensor kind {kind!r}; use one of: {', '.join(_UNITS)}",
            ru=f"неизвестный вид датчика {kind!r}; укажите один из: {', '.join(_UNITS)}",
        )
    specs = [chip(c) for c in (chips or DEFAULT_CHIPS[kind])]
    for s in specs:
        if s.kind != kind:
            raise ImukitError(
                f"{s.name} is a {s.kind} sensor, not {kind}; pick chips of one kind ({', '.join(chips_of(kind))})",
                ru=f"{s.name} — датчик вида {s.kind}, а не {kind}; выберите микросхемы одного вида ({', '.join(chips_of(kind))})",
            )
    u = tr(*_UNITS[kind], lang)

    def row(en: str, rus: str, values: list[str]) -> list[str]:
        return [tr(en, rus, lang), *values]

    rows = [
        row("Maker", "Производитель", [s.maker for s in specs]),
        row("Units", "Ед. измерения", [tr(*_UNIT_LINE[kind], lang)] * len(specs)),
        row("Size, mm", "Размеры, мм", [s.size_mm for s in specs]),
        row(f"Range, {u}", f"Диапазон, {u}", [_range(s) for s in specs]),
        row(
            f"Resolution (1 LSB), {u}",
            f"Разрешение 1 LSB, {u}",
            [fmt_number(s.resolution) for s in specs],
        ),
    ]
    if kind == "baro":
        rows.append(
            row(
                f"Accuracy (mean), {u}",
                f"Точность (средняя), {u}",
                [(s.accuracy or "—").replace(" hPa", "") for s in specs],
            )
        )
    rows += [
        row("Bits", "Разрядность, бит", [s.bits for s in specs]),
        row(
            "Data rate, Hz",
            "Частота измерений, Гц",
            [f"≤ {fmt_number(s.odr_max_hz)}" for s in specs],
        ),
        row("Supply voltage, V", "Напряжение питания, В", [_pair(*s.supply_v) for s in specs]),
        row("Current, µA", "Ток потребления, мкА", [_pair(*s.current_ua) for s in specs]),
        row("Operating range, °C", "Рабочий диапазон, °C", [_temp(*s.temp_c) for s in specs]),
    ]
    header = ["", *[s.name for s in specs]]
    return header, rows
