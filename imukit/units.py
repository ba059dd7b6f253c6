"""Unit conversions at the edges of the library. Inside, everything is SI.

SI here means: s, m/s², rad/s, µT (the field's customary unit, as in DESIGN.md),
Pa, °C. ``to_si(1, "g")`` is 9.80665 m/s²; ``from_si(x, "deg/s")`` gives °/s.
"""

from __future__ import annotations

import math

from imukit.errors import ImukitError
from imukit.i18n import tr

G0 = 9.80665
"""Standard gravity, m/s² (CGPM 1901; ISO 80000-3)."""

DEG = math.pi / 180.0
HOUR = 3600.0

# unit -> (quantity, factor to SI); value_si = value * factor
_FACTORS: dict[str, tuple[str, float]] = {
    # acceleration (SI: m/s²)
    "m/s^2": ("acceleration", 1.0),
    "m/s2": ("acceleration", 1.0),
    "g": ("acceleration", G0),
    "mg": ("acceleration", G0 * 1e-3),
    "ug": ("acceleration", G0 * 1e-6),
    # angular rate (SI: rad/s)
    "rad/s": ("angular_rate", 1.0),
    "deg/s": ("angular_rate", DEG),
    "dps": ("angular_rate", DEG),
    "deg/h": ("angular_rate", DEG / HOUR),
    "rpm": ("angular_rate", 2 * math.pi / 60.0),
    # angle (SI: rad)
    "rad": ("angle", 1.0),
    "deg": ("angle", DEG),
    # magnetic flux density (library unit: µT)
    "uT": ("magnetic_field", 1.0),
    "nT": ("magnetic_field", 1e-3),
    "mT": ("magnetic_field", 1e3),
    "T": ("magnetic_field", 1e6),
    "G": ("magnetic_field", 100.0),
    "mG": ("magnetic_field", 0.1),
    # pressure (SI: Pa)
    "Pa": ("pressure", 1.0),
    "hPa": ("pressure", 100.0),
    "mbar": ("pressure", 100.0),
    "kPa": ("pressure", 1000.0),
    "bar": ("pressure", 1e5),
    "atm": ("pressure", 101325.0),
    "mmHg": ("pressure", 133.322387415),
    # time (SI: s)
    "s": ("time", 1.0),
    "ms": ("time", 1e-3),
    "us": ("time", 1e-6),
    "ns": ("time", 1e-9),
    "min": ("time", 60.0),
    "h": ("time", HOUR),
    # length (SI: m)
    "m": ("length", 1.0),
    "cm": ("length", 0.01),
    "mm": ("length", 1e-3),
    "km": ("length", 1e3),
    # noise densities and Allan terms
    "deg/s/sqrt(Hz)": ("rate_noise_density", DEG),
    "rad/s/sqrt(Hz)": ("rate_noise_density", 1.0),
    "deg/sqrt(h)": ("rate_noise_density", DEG / 60.0),  # ARW: 1 °/√h = (π/180)/60 rad/√s
    "m/s^2/sqrt(Hz)": ("accel_noise_density", 1.0),
    "ug/sqrt(Hz)": ("accel_noise_density", G0 * 1e-6),
    "m/s/sqrt(h)": ("accel_noise_density", 1.0 / 60.0),  # VRW
    # temperature (SI here: °C; kelvin handled separately)
    "C": ("temperature", 1.0),
    "degC": ("temperature", 1.0),
}

_ALIASES = {
    "m/s²": "m/s^2",
    "°/s": "deg/s",
    "°": "deg",
    "µT": "uT",
    "μT": "uT",
    "Gs": "G",
    "gauss": "G",
    "°C": "C",
    "µg/√Hz": "ug/sqrt(Hz)",
    "°/√h": "deg/sqrt(h)",
    "°/h": "deg/h",
}


def _lookup(unit: str) -> tuple[str, float]:
    key = _ALIASES.get(unit, unit)
    if key not in _FACTORS:
        known = ", ".join(sorted(_FACTORS))
        raise ImukitError(f"unknown unit {unit!r}; known units: {known}")
    return _FACTORS[key]


def quantity(unit: str) -> str:
    """The physical quantity a unit measures, e.g. ``quantity("mg") == "acceleration"``."""
    return _lookup(unit)[0]


def factor(unit: str) -> float:
    """Multiply a value in ``unit`` by this to get SI."""
    return _lookup(unit)[1]


def to_si(value, unit: str):
    """Convert ``value`` (scalar or array) from ``unit`` to the library's SI unit."""
    if unit == "K":
        return value - 273.15
    return value * factor(unit)


def from_si(value, unit: str):
    """Convert ``value`` from the library's SI unit to ``unit``."""
    if unit == "K":
        return value + 273.15
    return value / factor(unit)


def convert(value, src: str, dst: str):
    """Convert between two units of the same quantity."""
    if src != "K" and dst != "K" and quantity(src) != quantity(dst):
        raise ImukitError(f"cannot convert {src} ({quantity(src)}) to {dst} ({quantity(dst)})")
    return from_si(to_si(value, src), dst)


# Units of the Recording channels, as stored in files (DESIGN.md, data contracts).
CHANNEL_UNITS = {
    "t": "s",
    "acc": "m/s^2",
    "gyr": "rad/s",
    "mag": "uT",
    "pressure": "Pa",
    "temp": "C",
}

# What people like to read on screen, per channel.
DISPLAY_UNITS = {
    "acc": "mg",
    "gyr": "deg/s",
    "mag": "uT",
    "pressure": "hPa",
    "temp": "C",
}

PRETTY = {
    "m/s^2": "m/s²",
    "deg/s": "°/s",
    "uT": "µT",
    "C": "°C",
    "deg": "°",
    "ug/sqrt(Hz)": "µg/√Hz",
    "deg/sqrt(h)": "°/√h",
    "deg/h": "°/h",
    "m/s/sqrt(h)": "m/s/√h",
    "deg/s/sqrt(Hz)": "°/s/√Hz",
}


# The display units that Russian text writes otherwise: (en, ru); the others read the same.
PRETTY_PAIRS = {
    "deg/s": ("°/s", "°/с"),
    "uT": ("µT", "мкТл"),
    "hPa": ("hPa", "гПа"),
}


def pretty(unit: str, lang: str = "en") -> str:
    """The unit as printed for people: ``pretty("deg/s") == "°/s"``, ``pretty("uT", "ru") == "мкТл"``."""
    en = PRETTY.get(unit, unit)
    return tr(*PRETTY_PAIRS.get(unit, (en, en)), lang)
