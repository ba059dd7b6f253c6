"""Numbers quoted in lesson 2 (the accelerometer), computed with imukit."""

from __future__ import annotations

import math


def compute() -> dict[str, str]:
    import numpy as np

    from imukit import rotations, units
    from imukit.hw.drivers.adxl345 import LSB_PER_G
    from imukit.sensors.presets import CHIPS

    g0 = units.G0
    adxl, bno = CHIPS["adxl344"], CHIPS["bno055_acc"]
    adxl_lsb_si = units.to_si(adxl.resolution, adxl.unit)
    bno_lsb_si = units.to_si(bno.resolution, bno.unit)
    offset_mg = 80.0  # the lecture's typical zero offset
    offset_si = units.to_si(offset_mg, "mg")

    # the spring-mass model: x = a / ω0², and the differential comb capacitance ΔC/C0 ≈ 2x/d
    f0 = 3000.0
    x_per_g = g0 / (2 * math.pi * f0) ** 2
    gap = 2e-6

    pitch = math.radians(30.0)
    q = rotations.from_euler(0.0, pitch, 0.0)
    f = rotations.rotate_inverse(q, np.array([0.0, 0.0, g0]))
    f_mg = units.from_si(f, "mg")
    tilt = math.degrees(math.acos(f[2] / float(np.linalg.norm(f))))

    return {
        "g0": f"{g0:.5f}",
        "adxl344_lsb_mg": f"{units.from_si(adxl_lsb_si, 'mg'):g}",
        "adxl344_lsb_g": f"{adxl.resolution:g}",
        # the datasheet's typical full-resolution step, 1/256 g: what the driver and exercise 03 use
        "adxl344_lsb_mg_exact": f"{1000.0 / LSB_PER_G:.1f}",
        "adxl344_lsb_si": f"{adxl_lsb_si:.4f}",
        "adxl344_bits": adxl.bits,
        "adxl344_odr_hz": f"{adxl.odr_max_hz:.0f}",
        "bno055_lsb_mg": f"{units.from_si(bno_lsb_si, 'mg'):g}",
        "bno055_odr_hz": f"{bno.odr_max_hz:.0f}",
        "offset_mg": f"{offset_mg:.0f}",
        "offset_g": f"{units.from_si(offset_si, 'g'):.2f}",
        "offset_si": f"{offset_si:.3f}",
        "offset_tilt_deg": f"{math.degrees(math.asin(offset_si / g0)):.1f}",
        "adxl344_lsb_tilt_deg": f"{math.degrees(math.asin(adxl_lsb_si / g0)):.2f}",
        "f0_khz": f"{f0 / 1000:g}",
        "x_per_g_nm": f"{x_per_g * 1e9:.1f}",
        "gap_um": f"{gap * 1e6:g}",
        "dc_per_g_pct": f"{100 * 2 * x_per_g / gap:.1f}",
        "ex_pitch_deg": "30",
        "ex_fx_mg": f"{f_mg[0]:.1f}",
        "ex_fy_mg": f"{f_mg[1] + 0.0:.1f}",
        "ex_fz_mg": f"{f_mg[2]:.1f}",
        "ex_tilt_deg": f"{tilt:.2f}",
        # the reading a driver gets: the datasheet step, not the rounded one of the table
        "ex_fx_lsb": f"{f[0] / (g0 / LSB_PER_G):.0f}",
    }
