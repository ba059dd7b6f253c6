"""Numbers quoted in lesson 10: temperature models of offset and sensitivity fitted from a
simulated thermal-chamber ramp (imukit.calib.thermal.fit_thermal), the gyroscope's scale on a
rate table at three temperatures (imukit.calib.gyro.fit_gyro), and what a 20 °C warm-up does.

The recordings are those of the lesson's Try-it commands, made and fitted as the CLI does it (the
motions' default parameters, the same rates and seeds, T_ref the fit's default), so a student who
runs them reads these numbers:
    imukit simulate thermal_ramp --rate 20 --seed 1 -o ramp.csv
    imukit calibrate thermal ramp.csv -o gyr_t.json --channel gyr
    imukit simulate thermal_ramp -r 20 -p faces=+z,-z,+x,-x,+y,-y --seed 1 -o ramp6.csv
    imukit calibrate thermal ramp6.csv -o acc_t.json --channel acc --degree 2
    imukit simulate turntable -p temp_c=-10 --seed 1 -o cold.csv   (and 25, 50 °C)
    imukit calibrate gyro cold.csv -o cold.json --angle 360
"""

import inspect
import math
import tempfile
from pathlib import Path

import numpy as np

from imukit.calib.gyro import fit_gyro
from imukit.calib.thermal import fit_thermal
from imukit.io.reader import load
from imukit.sensors.presets import imu
from imukit.sim import simulate, thermal_ramp, turntable
from imukit.units import G0, from_si

FACES = ("+z", "-z", "+x", "-x", "+y", "-y")  # -p faces=+z,-z,+x,-x,+y,-y
RATE_HZ = 20.0  # --rate 20
SEED = 1  # --seed 1, every recording
WARM_FROM_C, WARMUP_C = 25.0, 20.0  # a board at room temperature that warms up by 20 °C
TABLE_TEMPS = (-10.0, 25.0, 50.0)
TABLE_RATE_HZ = 100.0  # imukit simulate's default --rate


def _default(func, name):
    return inspect.signature(func).parameters[name].default


def _as_saved(rec, folder: str):
    """The recording as imukit simulate -o x.csv writes it and imukit calibrate reads it back (the
    CSV's rounding moves the still mask by a sample or so, and the text quotes the sample count)."""
    path = Path(folder) / "rec.csv"
    rec.save(path)
    return load(path)


def _about(tc: np.ndarray, u: float) -> tuple[float, float]:
    """The simulator's Σ cⱼ·uʲ (u from its temp_ref, j = 1, 2) re-expanded about u: slope, curvature."""
    c1, c2 = tc[0], tc[1]
    return c1 + 2.0 * c2 * u, c2


def compute() -> dict[str, str]:
    board = imu("course")
    acc, gyr = board.acc, board.gyr
    one_face = thermal_ramp()
    six_faces = thermal_ramp(faces=FACES)
    with tempfile.TemporaryDirectory() as folder:
        rec1 = _as_saved(simulate(one_face, board, rate_hz=RATE_HZ, rng=SEED)[0], folder)
        rec6 = _as_saved(simulate(six_faces, board, rate_hz=RATE_HZ, rng=SEED)[0], folder)
    th_gyr = fit_thermal(rec1, "gyr", degree=2)
    th_acc = fit_thermal(rec6, "acc", degree=2)
    th_acc1 = fit_thermal(rec6, "acc", degree=1)

    mg = from_si(1.0, "mg")  # mg per m/s²
    dps = math.degrees(1.0)

    # The set coefficients about the fit's T_ref (the median of the recorded temperature). The
    # board's thermometer reads board.thermo.offset high, so the chip is that much cooler.
    def set_about(model, t_ref):
        u = t_ref - board.thermo.offset - model.temp_ref
        z1, z2 = _about(model.offset_tc[:, 0], u)
        s1, s2 = _about(model.scale_tc[:, 0], u)
        s0 = 1.0 + model.scale_error[0] + model.scale_tc[0, 0] * u + model.scale_tc[1, 0] * u * u
        return z1, z2, s1 / s0  # the fit's k₁ is relative to the sensitivity at T_ref

    acc_z1, acc_z2, acc_k1 = set_about(acc, th_acc.t_ref)
    gyr_z1, gyr_z2, _ = set_about(gyr, th_gyr.t_ref)

    # A 20 °C warm-up from room temperature, through the fitted models.
    t0, t1 = np.array([WARM_FROM_C]), np.array([WARM_FROM_C + WARMUP_C])
    d_gyr = (th_gyr.offset_at(t1) - th_gyr.offset_at(t0))[0]  # rad/s
    d_acc = (th_acc.offset_at(t1) - th_acc.offset_at(t0))[0]  # m/s²
    d_gain = (th_acc.gain_at(t1) - th_acc.gain_at(t0))[0]
    tilt_err_deg = math.degrees(math.atan(abs(d_acc[0]) / G0))

    # The gyroscope's scale needs motion: full turns on a rate table in the chamber.
    scales = []
    for temp in TABLE_TEMPS:
        r, _ = simulate(turntable(temp_c=temp), board, rate_hz=TABLE_RATE_HZ, rng=SEED)
        scales.append(fit_gyro(r, angle_deg=_default(turntable, "angle_deg")).scale[0])
    s_lo, s_mid, s_hi = scales
    slope_ppm = (s_hi - s_lo) / (TABLE_TEMPS[2] - TABLE_TEMPS[0]) / s_mid * 1e6

    if abs(th_acc.t_ref - th_gyr.t_ref) >= 0.05:  # the text quotes one T_ref for both
        raise ValueError(f"T_ref differs: {th_acc.t_ref} and {th_gyr.t_ref}")
    out = {
        "t_start": f"{_default(thermal_ramp, 't_start_c'):.0f}",
        "t_end": f"{_default(thermal_ramp, 't_end_c'):.0f}",
        "ramp": f"{_default(thermal_ramp, 'rate_c_per_min'):.0f}",
        "duration_min": f"{six_faces.duration / 60:.0f}",
        "dwell_s": f"{_default(thermal_ramp, 'dwell'):.0f}",
        "rate_hz": f"{RATE_HZ:.0f}",
        "t_ref": f"{th_acc.t_ref:.1f}",
        "thermo_offset": f"{board.thermo.offset:.1f}",
        "warm_from": f"{WARM_FROM_C:.0f}",
        "warmup": f"{WARMUP_C:.0f}",
        # accelerometer x: offset coefficients (set in the model / fitted), mg/°C and mg/°C²
        "acc_c1_true": f"{acc_z1 * mg:.3f}",
        "acc_c1_fit": f"{th_acc.offset[0, 1] * mg:.3f}",
        "acc_c2_true": f"{acc_z2 * mg:.5f}",
        "acc_c2_fit": f"{th_acc.offset[0, 2] * mg:.5f}",
        "acc_k1_true": f"{acc_k1 * 100:.4f}",
        "acc_k1_fit": f"{th_acc.gain[0, 1] * 100:.4f}",
        # gyroscope x: offset coefficients, °/s per °C and per °C²
        "gyr_c1_true": f"{gyr_z1 * dps:.4f}",
        "gyr_c1_fit": f"{th_gyr.offset[0, 1] * dps:.4f}",
        "gyr_c2_true": f"{gyr_z2 * dps:.6f}",
        "gyr_c2_fit": f"{th_gyr.offset[0, 2] * dps:.6f}",
        # as imukit calibrate thermal prints them (m/s², 3 digits), and in mg
        "acc_rms2_si": f"{th_acc.fit['residual_rms'][0]:.3g}",
        "acc_rms1_si": f"{th_acc1.fit['residual_rms'][0]:.3g}",
        "acc_rms2": f"{th_acc.fit['residual_rms'][0] * mg:.2f}",
        "acc_rms1": f"{th_acc1.fit['residual_rms'][0] * mg:.2f}",
        "n_samples": f"{th_acc.fit['n_samples']}",
        # the warm-up
        "warm_gyr_dps": f"{abs(d_gyr[0]) * dps:.2f}",
        "warm_gyr_deg_min": f"{abs(d_gyr[0]) * dps * 60:.0f}",
        "warm_acc_mg": f"{abs(d_acc[0]) * mg:.1f}",
        "warm_tilt_deg": f"{tilt_err_deg:.2f}",
        "warm_gain_pct": f"{abs(d_gain[0]) * 100:.2f}",
        # rate table: S as imukit calibrate gyro prints it (6 decimals)
        "table_lo": f"{TABLE_TEMPS[0]:.0f}",
        "table_mid": f"{TABLE_TEMPS[1]:.0f}",
        "table_hi": f"{TABLE_TEMPS[2]:.0f}",
        "sx_lo": f"{s_lo:.6f}",
        "sx_mid": f"{s_mid:.6f}",
        "sx_hi": f"{s_hi:.6f}",
        "sx_slope_ppm": f"{slope_ppm:.0f}",
        "gyr_k1_true_ppm": f"{gyr.scale_tc[0, 0] * 1e6:.0f}",
    }
    return out
