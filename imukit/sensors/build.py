"""Turn datasheet figures (ChipSpec.typical) into error models, in SI units.

The "typical" part takes every error at its datasheet magnitude with a fixed pattern
of signs and shares per axis (below), so that datasets and lessons are reproducible;
a ``part_seed`` draws another part, each pattern entry uniform in [-1, 1].

Conversions: non-linearity p (% of full scale) is split between a quadratic and a
cubic term so the extra output at +FS is p·FS (k₂ = p/(2·FS), k₃ = p/(2·FS²));
cross-axis c % fills the off-diagonal of C; alignment a° is a rotation vector of
that size; temperature coefficients are linear plus a quadratic term of 1 %/°C of
the linear one; white noise from the noise density (or an RMS at a stated rate).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from imukit.errors import ImukitError
from imukit.sensors.models import IMUModel, ScalarModel, TriadModel
from imukit.sensors.specs import ChipSpec
from imukit.units import DEG, G0, HOUR

ERROR_LEVELS = ("typical", "none")

_P = {
    "offset": [0.6, -0.8, 1.0],
    "scale": [0.7, -0.5, 0.9],
    "nonlin": [1.0, -0.6, 0.8],
    "cross": [[0.0, 0.5, -0.8], [-0.6, 0.0, 0.4], [0.9, -0.3, 0.0]],
    "align": [0.6, -0.9, 0.4],
    "tco": [-0.7, 0.9, 0.5],
    "tcs": [0.8, -0.6, 1.0],
    "gsens": [[0.3, -0.5, 1.0], [0.6, 0.2, -0.8], [-0.4, 0.9, 0.3]],
    "vre": [0.5, -0.8, 1.0],
    "supply": [0.5, -0.7, 0.9],
}

# Magnetic surroundings of a typical hobby board (battery, traces): µT and a matrix.
TYPICAL_HARD_IRON_UT = [15.0, -10.0, 25.0]
TYPICAL_SOFT_IRON = [[1.05, 0.03, -0.02], [0.03, 0.97, 0.04], [-0.02, 0.04, 1.02]]

# Temperature sensors on each board: (LSB °C, accuracy °C).
_THERMO = {"bno055": (1.0, 1.0), "mpu6050": (1 / 340, 1.0), "icm20948": (1 / 333.87, 1.0)}


def _patterns(part_seed: int | None) -> dict:
    if part_seed is None:
        return {k: np.asarray(v, dtype=float) for k, v in _P.items()}
    rng = np.random.default_rng(part_seed)
    out = {}
    for k, v in _P.items():
        v = np.asarray(v, dtype=float)
        draw = rng.uniform(-1.0, 1.0, v.shape)
        if k == "cross":
            draw = draw - np.diag(np.diag(draw))
        out[k] = draw
    return out


def _si(kind: str) -> tuple[str, float]:
    """(SI unit, factor from the spec's display unit to SI) for a triad kind."""
    return {"acc": ("m/s^2", G0), "gyr": ("rad/s", DEG), "mag": ("uT", 1.0)}[kind]


def triad_model(
    spec: ChipSpec, errors: str = "typical", part_seed: int | None = None
) -> TriadModel:
    """The error model of one triad chip."""
    unit, k = _si(spec.kind)
    fs = spec.full_scale * k
    base = TriadModel(kind=spec.kind, name=spec.name, unit=unit)
    if errors == "none":
        return base
    if errors != "typical":
        raise ImukitError(
            f"unknown error level {errors!r}; use one of: {', '.join(ERROR_LEVELS)}",
            ru=f"неизвестный уровень погрешностей {errors!r}; укажите один из: {', '.join(ERROR_LEVELS)}",
        )
    p = _patterns(part_seed)
    ty = spec.typical
    kw: dict = {}
    if spec.kind == "acc":
        off, tco, nd = (
            ty["offset_mg"] * 1e-3 * G0,
            ty["tco_mg_per_c"] * 1e-3 * G0,
            ty["noise_ug_rthz"] * 1e-6 * G0,
        )
        kw["bias_instability"] = ty["bias_instability_ug"] * 1e-6 * G0
        kw["bias_random_walk"] = ty["rw_ug_per_rts"] * 1e-6 * G0
        kw["offset_supply"] = p["supply"] * ty["supply_mg_per_v"] * 1e-3 * G0
    elif spec.kind == "gyr":
        off, tco, nd = ty["offset_dps"] * DEG, ty["tco_dps_per_c"] * DEG, ty["noise_dps_rthz"] * DEG
        kw["bias_instability"] = ty["bias_instability_dph"] * DEG / HOUR
        kw["bias_random_walk"] = ty["rw_dph_per_rth"] * DEG / HOUR / 60.0  # °/h/√h -> rad/s/√s
        kw["offset_supply"] = p["supply"] * ty["supply_dps_per_v"] * DEG
        kw["g_sensitivity"] = p["gsens"] * ty["g_sens_dps_per_g"] * DEG / G0
        kw["vibration_rectification"] = p["vre"] * ty["vre_dps_per_g2"] * DEG / G0**2
    else:
        off, tco = ty["offset_ut"], ty.get("tco_ut_per_c", 0.0)
        nd = ty["noise_ut_rms"] / np.sqrt(ty["noise_rate_hz"])
        kw["hard_iron"] = TYPICAL_HARD_IRON_UT
        kw["soft_iron"] = TYPICAL_SOFT_IRON
    nl = ty["nonlin_pct_fs"] / 100.0
    kw.update(
        offset=p["offset"] * off,
        scale_error=p["scale"] * ty["sens_tol_pct"] / 100.0,
        nonlin_quadratic=p["nonlin"] * nl / (2 * fs),
        nonlin_cubic=p["nonlin"][::-1] * nl / (2 * fs * fs),
        cross_axis=p["cross"] * ty["cross_axis_pct"] / 100.0,
        noise_density=nd,
        full_scale=fs,
        lsb=spec.resolution * k,
        odr_hz=spec.odr_max_hz,
    )
    if "align_deg" in ty:
        kw["alignment"] = p["align"] * ty["align_deg"] * DEG
    if tco:
        lin = p["tco"] * tco
        kw["offset_tc"] = np.vstack([lin, 0.01 * lin])
    if "tcs_pct_per_c" in ty:
        lin = p["tcs"] * ty["tcs_pct_per_c"] / 100.0
        kw["scale_tc"] = np.vstack([lin, 0.01 * lin])
    return TriadModel(kind=spec.kind, name=spec.name, unit=unit, **kw)


def baro_model(
    spec: ChipSpec, errors: str = "typical", part_seed: int | None = None
) -> ScalarModel:
    """The pressure channel (Pa) of a barometer chip."""
    base = ScalarModel(kind="pressure", name=spec.name, unit="Pa")
    if errors == "none":
        return base
    p = _patterns(part_seed)
    ty = spec.typical
    return ScalarModel(
        kind="pressure",
        name=spec.name,
        unit="Pa",
        offset=float(p["offset"][0] * ty["offset_hpa"] * 100.0),
        offset_tc=[float(p["tco"][0] * ty["tco_pa_per_c"])],
        noise_rms=ty["noise_rms_hpa"] * 100.0,
        lsb=spec.resolution * 100.0,
        range_lo=spec.range_lo * 100.0,
        range_hi=spec.range_hi * 100.0,
        odr_hz=spec.odr_max_hz,
    )


def thermo_model(
    name: str, lsb: float, accuracy: float, errors: str = "typical", part_seed: int | None = None
) -> ScalarModel:
    """A temperature sensor (°C) with an offset of its stated accuracy and its LSB."""
    base = ScalarModel(kind="temp", name=name, unit="C")
    if errors == "none":
        return base
    p = _patterns(part_seed)
    return ScalarModel(
        kind="temp",
        name=name,
        unit="C",
        offset=float(p["offset"][0] * accuracy),
        noise_rms=0.5 * lsb if lsb < 0.1 else None,
        lsb=lsb,
    )


def compose(
    parts: dict[str, ChipSpec],
    name: str = "custom",
    errors: str = "typical",
    part_seed: int | None = None,
    thermo_of: str | None = None,
    supply_v: float = 3.0,
) -> IMUModel:
    """An IMUModel from chips: ``parts`` maps a slot (acc, gyr, mag, baro) to a chip's spec
    (``presets.CHIPS[id]``; ``presets.imu`` looks up a ready board's).

    The temperature sensor is the barometer's when there is one, else the die sensor of
    ``thermo_of`` (bno055, mpu6050, icm20948), else none. Each chip has one model whatever it
    is combined with (the emulated I2C chips are built so).
    """
    if errors not in ERROR_LEVELS:
        raise ImukitError(
            f"unknown error level {errors!r}; use one of: {', '.join(ERROR_LEVELS)}",
            ru=f"неизвестный уровень погрешностей {errors!r}; укажите один из: {', '.join(ERROR_LEVELS)}",
        )
    kw = {}
    for slot in ("acc", "gyr", "mag"):
        if slot in parts:
            kw[slot] = dataclasses.replace(
                triad_model(parts[slot], errors, part_seed), supply_ref=supply_v
            )
    if "baro" in parts:
        spec = parts["baro"]
        kw["baro"] = baro_model(spec, errors, part_seed)
        kw["thermo"] = thermo_model(
            spec.name,
            spec.typical["temp_lsb_c"],
            spec.typical["temp_accuracy_c"],
            errors,
            part_seed,
        )
    elif thermo_of in _THERMO:
        lsb, acc = _THERMO[thermo_of]
        kw["thermo"] = thermo_model(thermo_of.upper(), lsb, acc, errors, part_seed)
    return IMUModel(name=name, supply_v=supply_v, **kw)
