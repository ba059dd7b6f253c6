"""Chips of the course and of classrooms, with their datasheet figures, and ready boards.

``CHIPS`` holds one :class:`ChipSpec` per sensor. The comparison figures follow the
lecture's tables (range, resolution of 1 LSB, bits, data rate, supply, current,
temperature); ``typical`` holds the datasheet's error figures in its own units.
Where a datasheet gives no figure (bias instability, random walk, supply
sensitivity) the value is a typical one for the class of part and is listed in
``note``. ``imu(board)`` turns these figures into an :class:`IMUModel`.
"""

from __future__ import annotations

from imukit.errors import ImukitError
from imukit.sensors.specs import ChipSpec

_BNO = "Bosch Sensortec, BNO055 Intelligent 9-axis absolute orientation sensor, datasheet BST-BNO055-DS000"
_MPU = "InvenSense, MPU-6000 and MPU-6050 Product Specification, PS-MPU-6000A-00 Rev. 3.4"
_ICM = "InvenSense (TDK), ICM-20948 World's Lowest Power 9-Axis MEMS MotionTracking Device, datasheet DS-000189"
_AKM = "Asahi Kasei Microdevices, AK09916 3-axis Electronic Compass, datasheet 015007392-E-02"
_CLASS = (
    "bias instability, random walk and supply figures: typical of the class (not in the datasheet)"
)

CHIPS: dict[str, ChipSpec] = {
    "lps331ap": ChipSpec(
        name="LPS331AP",
        maker="STMicroelectronics",
        kind="baro",
        unit="hPa",
        range_lo=260.0,
        range_hi=1260.0,
        resolution=2.4e-4,
        bits="24",
        odr_max_hz=25.0,
        supply_v=(1.7, 3.6),
        current_ua=(5.5, 30.0),
        temp_c=(-40.0, 85.0),
        size_mm="3 × 3 × 1",
        accuracy="±0.1 hPa",
        source="STMicroelectronics, LPS331AP MEMS pressure sensor: 260-1260 mbar absolute digital output barometer, datasheet Doc ID 022112 Rev 7",
        note="offset temperature coefficient: typical of the class (not in the datasheet)",
        typical={
            "noise_rms_hpa": 0.020,
            "offset_hpa": 0.1,
            "tco_pa_per_c": 1.0,
            "temp_accuracy_c": 2.0,
            "temp_lsb_c": 1 / 480,
        },
    ),
    "bmp280": ChipSpec(
        name="BMP280",
        maker="Bosch",
        kind="baro",
        unit="hPa",
        range_lo=300.0,
        range_hi=1100.0,
        resolution=0.0016,
        bits="16–20",
        odr_max_hz=157.0,
        supply_v=(1.7, 3.6),
        current_ua=(2.8, 1000.0),
        temp_c=(-40.0, 85.0),
        size_mm="2 × 2.5 × 0.95",
        accuracy="±0.12 hPa",
        source="Bosch Sensortec, BMP280 Digital pressure sensor, datasheet BST-BMP280-DS001",
        typical={
            "noise_rms_hpa": 0.013,
            "offset_hpa": 0.12,
            "tco_pa_per_c": 1.5,
            "temp_accuracy_c": 0.5,
            "temp_lsb_c": 0.01,
        },
    ),
    "adxl344": ChipSpec(
        name="ADXL344",
        maker="Analog Devices",
        kind="acc",
        unit="g",
        range_lo=-16.0,
        range_hi=16.0,
        resolution=0.004,
        bits="10–13",
        odr_max_hz=3200.0,
        supply_v=(1.7, 2.75),
        current_ua=(0.2, 140.0),
        temp_c=(-40.0, 85.0),
        size_mm="3 × 3 × 0.95",
        source="Analog Devices, ADXL344 3-Axis ±2 g/±4 g/±8 g/±16 g Ultralow Power Digital MEMS Accelerometer, data sheet Rev. 0",
        note="noise density as the ADXL34x family (290 µg/√Hz, x/y); " + _CLASS,
        typical={
            "offset_mg": 50.0,
            "sens_tol_pct": 5.0,
            "nonlin_pct_fs": 0.5,
            "cross_axis_pct": 1.0,
            "align_deg": 0.3,
            "tco_mg_per_c": 0.8,
            "tcs_pct_per_c": 0.01,
            "noise_ug_rthz": 290.0,
            "bias_instability_ug": 100.0,
            "rw_ug_per_rts": 2.0,
            "supply_mg_per_v": 20.0,
        },
    ),
    "bno055_acc": ChipSpec(
        name="BNO055",
        maker="Bosch",
        kind="acc",
        unit="g",
        range_lo=-16.0,
        range_hi=16.0,
        resolution=0.001,
        bits="14",
        odr_max_hz=100.0,
        supply_v=(2.4, 3.6),
        current_ua=(330.0, 12300.0),
        temp_c=(-40.0, 85.0),
        size_mm="3.8 × 5.2 × 1.13",
        source=_BNO,
        note=_CLASS,
        typical={
            "offset_mg": 80.0,
            "sens_tol_pct": 1.0,
            "nonlin_pct_fs": 0.5,
            "cross_axis_pct": 2.0,
            "align_deg": 0.5,
            "tco_mg_per_c": 1.0,
            "tcs_pct_per_c": 0.03,
            "noise_ug_rthz": 150.0,
            "bias_instability_ug": 60.0,
            "rw_ug_per_rts": 1.5,
            "supply_mg_per_v": 10.0,
        },
    ),
    "bno055_gyr": ChipSpec(
        name="BNO055",
        maker="Bosch",
        kind="gyr",
        unit="°/s",
        range_lo=-2000.0,
        range_hi=2000.0,
        resolution=0.06,
        bits="16",
        odr_max_hz=100.0,
        supply_v=(2.4, 3.6),
        current_ua=(330.0, 12300.0),
        temp_c=(-40.0, 85.0),
        size_mm="3.8 × 5.2 × 1.13",
        source=_BNO,
        note=_CLASS,
        typical={
            "offset_dps": 1.0,
            "sens_tol_pct": 1.0,
            "nonlin_pct_fs": 0.05,
            "cross_axis_pct": 1.0,
            "align_deg": 0.5,
            "tco_dps_per_c": 0.03,
            "tcs_pct_per_c": 0.03,
            "noise_dps_rthz": 0.014,
            "g_sens_dps_per_g": 0.1,
            "bias_instability_dph": 15.0,
            "rw_dph_per_rth": 30.0,
            "supply_dps_per_v": 0.1,
            "vre_dps_per_g2": 0.02,
        },
    ),
    "bno055_mag": ChipSpec(
        name="BNO055",
        maker="Bosch",
        kind="mag",
        unit="µT",
        range_lo=-1300.0,
        range_hi=1300.0,
        resolution=0.3,
        bits="13 (x, y) / 15 (z)",
        odr_max_hz=50.0,
        range_text="±1300 (x, y) / ±2500 (z)",
        supply_v=(2.4, 3.6),
        current_ua=(330.0, 12300.0),
        temp_c=(-40.0, 85.0),
        size_mm="3.8 × 5.2 × 1.13",
        source=_BNO,
        note="range ±1300 µT on x, y and ±2500 µT on z; 13 bits on x, y, 15 on z",
        typical={
            "offset_ut": 5.0,
            "sens_tol_pct": 2.0,
            "nonlin_pct_fs": 1.0,
            "cross_axis_pct": 1.0,
            "noise_ut_rms": 0.6,
            "noise_rate_hz": 20.0,
            "range_z_ut": 2500.0,
        },
    ),
    "i3g4250d": ChipSpec(
        name="I3G4250D",
        maker="STMicroelectronics",
        kind="gyr",
        unit="°/s",
        range_lo=-2000.0,
        range_hi=2000.0,
        resolution=0.07,
        bits="16",
        odr_max_hz=840.0,
        supply_v=(2.4, 3.6),
        current_ua=(5.0, 6100.0),
        temp_c=(-40.0, 85.0),
        size_mm="4 × 4 × 1.1",
        source="STMicroelectronics, I3G4250D MEMS motion sensor: 3-axis digital output gyroscope, datasheet DocID027628 Rev 2",
        note=_CLASS,
        typical={
            "offset_dps": 25.0,
            "sens_tol_pct": 2.0,
            "nonlin_pct_fs": 0.2,
            "cross_axis_pct": 2.0,
            "align_deg": 0.5,
            "tco_dps_per_c": 0.04,
            "tcs_pct_per_c": 0.01,
            "noise_dps_rthz": 0.03,
            "g_sens_dps_per_g": 0.05,
            "bias_instability_dph": 20.0,
            "rw_dph_per_rth": 40.0,
            "supply_dps_per_v": 0.2,
            "vre_dps_per_g2": 0.02,
        },
    ),
    "ak09916c": ChipSpec(
        name="AK09916C",
        maker="AKM",
        kind="mag",
        unit="µT",
        range_lo=-5000.0,
        range_hi=5000.0,
        resolution=0.15,
        bits="16",
        odr_max_hz=100.0,
        supply_v=(1.65, 1.95),
        current_ua=(1.0, 1100.0),
        temp_c=(-30.0, 85.0),
        size_mm="1.2 × 0.8 × 0.5",
        source=_AKM,
        note="the datasheet's register range is ±4912 µT; noise: typical of Hall compasses",
        typical={
            "offset_ut": 10.0,
            "sens_tol_pct": 2.0,
            "nonlin_pct_fs": 0.5,
            "cross_axis_pct": 1.0,
            "noise_ut_rms": 0.4,
            "noise_rate_hz": 100.0,
        },
    ),
    "mpu6050_acc": ChipSpec(
        name="MPU-6050",
        maker="InvenSense",
        kind="acc",
        unit="g",
        range_lo=-16.0,
        range_hi=16.0,
        resolution=16 / 32768,
        bits="16",
        odr_max_hz=1000.0,
        supply_v=(2.375, 3.46),
        current_ua=(10.0, 3900.0),
        temp_c=(-40.0, 85.0),
        size_mm="4 × 4 × 0.9",
        source=_MPU,
        note="resolution at ±16 g (0.061 mg/LSB at ±2 g); " + _CLASS,
        typical={
            "offset_mg": 50.0,
            "sens_tol_pct": 3.0,
            "nonlin_pct_fs": 0.5,
            "cross_axis_pct": 2.0,
            "align_deg": 0.5,
            "tco_mg_per_c": 0.5,
            "tcs_pct_per_c": 0.02,
            "noise_ug_rthz": 400.0,
            "bias_instability_ug": 80.0,
            "rw_ug_per_rts": 3.0,
            "supply_mg_per_v": 20.0,
        },
    ),
    "mpu6050_gyr": ChipSpec(
        name="MPU-6050",
        maker="InvenSense",
        kind="gyr",
        unit="°/s",
        range_lo=-2000.0,
        range_hi=2000.0,
        resolution=2000 / 32768,
        bits="16",
        odr_max_hz=8000.0,
        supply_v=(2.375, 3.46),
        current_ua=(5.0, 3900.0),
        temp_c=(-40.0, 85.0),
        size_mm="4 × 4 × 0.9",
        source=_MPU,
        note="resolution at ±2000 °/s (0.0076 °/s at ±250 °/s); " + _CLASS,
        typical={
            "offset_dps": 20.0,
            "sens_tol_pct": 3.0,
            "nonlin_pct_fs": 0.2,
            "cross_axis_pct": 2.0,
            "align_deg": 0.5,
            "tco_dps_per_c": 0.16,
            "tcs_pct_per_c": 0.02,
            "noise_dps_rthz": 0.005,
            "g_sens_dps_per_g": 0.1,
            "bias_instability_dph": 10.0,
            "rw_dph_per_rth": 20.0,
            "supply_dps_per_v": 0.2,
            "vre_dps_per_g2": 0.02,
        },
    ),
    "icm20948_acc": ChipSpec(
        name="ICM-20948",
        maker="TDK InvenSense",
        kind="acc",
        unit="g",
        range_lo=-16.0,
        range_hi=16.0,
        resolution=16 / 32768,
        bits="16",
        odr_max_hz=4500.0,
        supply_v=(1.71, 3.6),
        current_ua=(8.0, 3110.0),
        temp_c=(-40.0, 85.0),
        size_mm="3 × 3 × 1",
        source=_ICM,
        note="resolution at ±16 g (0.061 mg/LSB at ±2 g); " + _CLASS,
        typical={
            "offset_mg": 25.0,
            "sens_tol_pct": 0.5,
            "nonlin_pct_fs": 0.5,
            "cross_axis_pct": 2.0,
            "align_deg": 0.5,
            "tco_mg_per_c": 0.8,
            "tcs_pct_per_c": 0.026,
            "noise_ug_rthz": 230.0,
            "bias_instability_ug": 50.0,
            "rw_ug_per_rts": 2.0,
            "supply_mg_per_v": 10.0,
        },
    ),
    "icm20948_gyr": ChipSpec(
        name="ICM-20948",
        maker="TDK InvenSense",
        kind="gyr",
        unit="°/s",
        range_lo=-2000.0,
        range_hi=2000.0,
        resolution=2000 / 32768,
        bits="16",
        odr_max_hz=9000.0,
        supply_v=(1.71, 3.6),
        current_ua=(8.0, 3110.0),
        temp_c=(-40.0, 85.0),
        size_mm="3 × 3 × 1",
        source=_ICM,
        note="resolution at ±2000 °/s (0.0076 °/s at ±250 °/s); " + _CLASS,
        typical={
            "offset_dps": 5.0,
            "sens_tol_pct": 1.5,
            "nonlin_pct_fs": 0.1,
            "cross_axis_pct": 2.0,
            "align_deg": 0.5,
            "tco_dps_per_c": 0.05,
            "tcs_pct_per_c": 0.02,
            "noise_dps_rthz": 0.015,
            "g_sens_dps_per_g": 0.1,
            "bias_instability_dph": 10.0,
            "rw_dph_per_rth": 25.0,
            "supply_dps_per_v": 0.1,
            "vre_dps_per_g2": 0.02,
        },
    ),
}

# Boards: which chip provides each sensor. "course" is the lecture's set of chips.
BOARDS: dict[str, dict[str, str]] = {
    "bno055": {"acc": "bno055_acc", "gyr": "bno055_gyr", "mag": "bno055_mag"},
    "mpu6050": {"acc": "mpu6050_acc", "gyr": "mpu6050_gyr"},
    "icm20948": {"acc": "icm20948_acc", "gyr": "icm20948_gyr", "mag": "ak09916c"},
    "course": {"acc": "adxl344", "gyr": "i3g4250d", "mag": "ak09916c", "baro": "bmp280"},
}

# The emulated I2C chips (imukit.hw.emulated): which sensor model each one carries.
CHIP_SENSORS: dict[str, dict[str, str]] = {
    "bmp280": {"baro": "bmp280"},
    "lps331ap": {"baro": "lps331ap"},
    "adxl344": {"acc": "adxl344"},
    "adxl345": {
        "acc": "adxl344"
    },  # no ADXL345 figures here: the ADXL34x family's are the same class
    "i3g4250d": {"gyr": "i3g4250d"},
    "ak09916": {"mag": "ak09916c"},
    "bno055": BOARDS["bno055"],
    "mpu6050": BOARDS["mpu6050"],
    "icm20948": BOARDS["icm20948"],
}

BOARD_TITLES = {
    "bno055": "Bosch BNO055 (accelerometer, gyroscope, magnetometer)",
    "mpu6050": "InvenSense MPU-6050 (accelerometer, gyroscope)",
    "icm20948": "TDK ICM-20948 (accelerometer, gyroscope, AK09916 magnetometer)",
    "course": "the lecture's chips: ADXL344 + I3G4250D + AK09916C + BMP280",
}


def chip(name: str) -> ChipSpec:
    """The spec of a chip id (``"adxl344"``), with a clear error listing the ids."""
    key = name.lower().replace("-", "")
    if key not in CHIPS:
        raise ImukitError(
            f"unknown chip {name!r}; known chips: {', '.join(CHIPS)}",
            ru=f"неизвестная микросхема {name!r}; известные микросхемы: {', '.join(CHIPS)}",
        )
    return CHIPS[key]


def imu(name: str = "course", errors: str = "typical", part_seed: int | None = None):
    """A board model: ``name`` in BOARDS, ``errors`` "typical" (datasheet figures) or "none".

    The typical part has each error at its datasheet magnitude with a fixed pattern of
    signs (so files and lessons are reproducible); ``part_seed`` draws a different part,
    each error uniformly within ± its datasheet figure.
    """
    key = name.lower().replace("-", "")
    if key not in BOARDS:
        raise ImukitError(
            f"unknown board {name!r}; known boards: {', '.join(BOARDS)}",
            ru=f"неизвестная плата {name!r}; известные платы: {', '.join(BOARDS)}",
        )
    # numpy only when a model is built: lessons read the presets without it
    from imukit.sensors.build import compose

    # The ADXL344 of the course board runs at most at 2.75 V; the others at 3 V. The
    # supply terms are referred to this nominal voltage, so at nominal they add nothing.
    supply = 2.5 if key == "course" else 3.0
    parts = {slot: CHIPS[chip_id] for slot, chip_id in BOARDS[key].items()}
    return compose(parts, key, errors, part_seed, thermo_of=key, supply_v=supply)
