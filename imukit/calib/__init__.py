"""Calibration of the accelerometer, gyroscope and magnetometer (lessons 8–11).

The triad model is in ``model``, the temperature model in ``thermal``, the file format and loading
by kind in ``fileformat``, applying a set of calibrations in ``chain`` (``imukit.calib.apply``);
the fits in accel, gyro, mag and thermal, their generic least-squares tools in ``lsq``;
still-segment detection in static (docs/DESIGN.md, "Calibration files").
"""

from imukit.calib.accel import (
    fit_accel,
    fit_orientation_free,
    fit_six_position,
    local_gravity,
    six_position_covariance,
)
from imukit.calib.chain import apply
from imukit.calib.fileformat import load_calibration
from imukit.calib.gyro import fit_gyro
from imukit.calib.mag import fit_mag, mag_crb
from imukit.calib.model import TriadCalibration
from imukit.calib.static import detect_static, group_poses
from imukit.calib.thermal import ThermalCalibration, fit_thermal

__all__ = [
    "TriadCalibration",
    "ThermalCalibration",
    "load_calibration",
    "apply",
    "fit_six_position",
    "fit_orientation_free",
    "fit_accel",
    "six_position_covariance",
    "local_gravity",
    "fit_gyro",
    "fit_mag",
    "mag_crb",
    "fit_thermal",
    "detect_static",
    "group_poses",
]
