"""Sensor error models and chip presets from datasheets.

``imu("course")`` is the lecture's board (ADXL344 + I3G4250D + AK09916C + BMP280);
``TriadModel`` / ``ScalarModel`` hold one error per field, off by default.
Importing this package is numpy-free (specs, presets and tables are); the models
load on first use of their names.
"""

from imukit.sensors.presets import BOARDS, CHIPS, chip, imu
from imukit.sensors.specs import ChipSpec

_MODELS = ("SCALAR_ERRORS", "TRIAD_ERRORS", "IMUModel", "ScalarModel", "TriadModel")


def __getattr__(name: str):
    if name in _MODELS:
        # numpy with the models, on first use: lessons read the presets without it
        from imukit.sensors import models

        return getattr(models, name)
    raise AttributeError(f"module 'imukit.sensors' has no attribute {name!r}")


__all__ = ["BOARDS", "CHIPS", "ChipSpec", "chip", "imu", *_MODELS]
