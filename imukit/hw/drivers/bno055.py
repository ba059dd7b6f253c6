"""Bosch BNO055 driver in its raw (non-fusion) AMG mode: accelerometer, gyroscope, magnetometer.

Source: Bosch Sensortec, "BNO055 Intelligent 9-axis absolute orientation sensor" data sheet,
BST-BNO055-DS000. Page 0: CHIP_ID 0x00 = 0xA0, PAGE_ID 0x07, ACC_DATA 0x08, MAG_DATA 0x0E,
GYR_DATA 0x14 (each x, y, z little-endian int16), TEMP 0x34, UNIT_SEL 0x3B, OPR_MODE 0x3D
(CONFIGMODE 0x00, AMG 0x07), PWR_MODE 0x3E, SYS_TRIGGER 0x3F (RST_SYS bit 5).
Page 1: ACC_Config 0x08 (range bits 1:0, bandwidth 4:2), MAG_Config 0x09 (data rate 2:0),
GYR_Config_0 0x0A (range 2:0, bandwidth 5:3). Output scales (section 3.6.4): 1 m/s² = 100 LSB,
1 °/s = 16 LSB, 1 µT = 16 LSB, 1 °C = 1 LSB; they do not depend on the range.
The 16 LSB per °/s holds in dps units (UNIT_SEL bit 1 = 0, which the driver writes); in rad/s
units the chip scales to 900 LSB per rad/s instead, which is not 16 * 180/pi.
Addresses 0x28 (COM3 low) and 0x29 (COM3 high). IDs on page 0: ACC_ID 0x01 = 0xFB, MAG_ID 0x02
= 0x32, GYR_ID 0x03 = 0x0F. Register addresses, bit fields and codes cross-checked with Bosch
Sensortec's BNO055 API (bno055.h: BNO055_ACCEL_BW_POS 2, BNO055_GYRO_BW_POS 3, range, bandwidth
and MAG data-rate codes, BNO055_ACCEL_DIV_MSQ 100, BNO055_GYRO_DIV_DPS 16, BNO055_MAG_DIV_UT 16).
Axes here are the chip's own (AXIS_MAP left at its default).
"""

from __future__ import annotations

import math

from imukit.hw.drivers.base import Driver, nearest, pick
from imukit.hw.i2c import s16

CHIP_ID = 0x00
PAGE_ID = 0x07
ACC_DATA = 0x08
TEMP = 0x34
UNIT_SEL = 0x3B
OPR_MODE = 0x3D
PWR_MODE = 0x3E
SYS_TRIGGER = 0x3F
# page 1
ACC_CONFIG = 0x08
MAG_CONFIG = 0x09
GYR_CONFIG_0 = 0x0A

MODE_CONFIG = 0x00
MODE_AMG = 0x07

ACC_RANGE = {2: 0, 4: 1, 8: 2, 16: 3}
ACC_BW = {7.81: 0, 15.63: 1, 31.25: 2, 62.5: 3, 125: 4, 250: 5, 500: 6, 1000: 7}
GYR_RANGE = {2000: 0, 1000: 1, 500: 2, 250: 3, 125: 4}
GYR_BW = {523: 0, 230: 1, 116: 2, 47: 3, 23: 4, 12: 5, 64: 6, 32: 7}
MAG_RATE = {2: 0, 6: 1, 8: 2, 10: 3, 15: 4, 20: 5, 25: 6, 30: 7}

ACC_LSB = 100.0  # LSB per m/s²
GYR_LSB = 16.0  # LSB per °/s
MAG_LSB = 16.0  # LSB per µT


_GYR_ODR = {523: 2000, 230: 1000, 116: 1000, 47: 400, 23: 200, 12: 100, 64: 200, 32: 100}
"""Gyroscope bandwidth (Hz) -> output data rate (Hz)."""


class BNO055(Driver):
    """BNO055 in AMG mode: acc (m/s²), gyr (rad/s), mag (µT), temp (°C); no on-chip fusion.

    Settings: ``acc_range_g`` (2, 4, 8, 16), ``gyr_range_dps`` (125 ... 2000), ``acc_bw_hz``,
    ``gyr_bw_hz``, ``mag_rate_hz`` (2 ... 30), ``rate_hz`` (how often the host reads; the
    accelerometer and gyroscope update at their bandwidth, the magnetometer at mag_rate_hz).
    """

    chip = "bno055"
    title = "BNO055"
    datasheet = "Bosch Sensortec BNO055 data sheet, BST-BNO055-DS000"
    addresses = (0x28, 0x29)
    id_register = CHIP_ID
    expected_id = 0xA0
    channels = ("acc", "gyr", "mag", "temp")

    @classmethod
    def defaults(cls) -> dict:
        return {
            "acc_range_g": 4,
            "gyr_range_dps": 2000,
            "acc_bw_hz": 62.5,
            "gyr_bw_hz": 32,
            "mag_rate_hz": 20,
            "rate_hz": 100.0,
        }

    def configure(self) -> None:
        s = self.settings
        acc = pick(ACC_RANGE, s["acc_range_g"], "accelerometer range (g)", self.title)
        gyr = pick(GYR_RANGE, s["gyr_range_dps"], "gyroscope range (dps)", self.title)
        abw = pick(ACC_BW, s["acc_bw_hz"], "accelerometer bandwidth (Hz)", self.title)
        gbw = pick(GYR_BW, s["gyr_bw_hz"], "gyroscope bandwidth (Hz)", self.title)
        s["mag_rate_hz"], mrate = nearest(MAG_RATE, s["mag_rate_hz"])
        self.regs.write(PAGE_ID, 0)
        self.regs.write(OPR_MODE, MODE_CONFIG)
        self.pause(0.025)  # any mode -> CONFIGMODE takes 19 ms (table 3-6)
        self.regs.write(PWR_MODE, 0x00)  # normal power
        self.regs.write(UNIT_SEL, 0x00)  # m/s², °/s, degrees, °C
        self.regs.write(PAGE_ID, 1)
        self.regs.write(ACC_CONFIG, acc | (abw << 2))
        self.regs.write(GYR_CONFIG_0, gyr | (gbw << 3))
        self.regs.write(MAG_CONFIG, mrate | (0b01 << 3))  # regular operation mode, normal power
        self.regs.write(PAGE_ID, 0)
        self.regs.write(OPR_MODE, MODE_AMG)
        self.pause(0.01)  # CONFIGMODE -> any mode takes 7 ms

    def read(self) -> dict:
        d = self.regs.read_block(ACC_DATA, 18)
        v = [s16(d[i], d[i + 1]) for i in range(0, 18, 2)]
        t = self.regs.read(TEMP)
        k = math.pi / 180.0 / GYR_LSB
        return {
            "acc": (v[0] / ACC_LSB, v[1] / ACC_LSB, v[2] / ACC_LSB),
            "mag": (v[3] / MAG_LSB, v[4] / MAG_LSB, v[5] / MAG_LSB),
            "gyr": (v[6] * k, v[7] * k, v[8] * k),
            "temp": float(t - 256 if t & 0x80 else t),
        }

    def update_rates(self) -> dict[str, float]:
        # AMG mode: the accelerometer's data rate is twice its bandwidth, the gyroscope's
        # follows its bandwidth code (the BMA280/BMG160 inside, datasheet section 3.5)
        s = self.settings
        return {
            "acc": 2.0 * float(s["acc_bw_hz"]),
            "gyr": float(_GYR_ODR.get(s["gyr_bw_hz"], 100.0)),
            "mag": float(s["mag_rate_hz"]),
        }

    def scales(self) -> dict:
        return {
            "acc_si_per_lsb": 1 / ACC_LSB,
            "gyr_si_per_lsb": math.pi / 180.0 / GYR_LSB,
            "mag_si_per_lsb": 1 / MAG_LSB,
        }
