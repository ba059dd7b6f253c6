"""Instructor tests of exercise 01."""

import numpy as np

from imukit.course.expect import close
from imukit.course.student import student

pressure_to_altitude = student("altitude").pressure_to_altitude


def test_one_metre_is_about_12_pa_near_sea_level():
    dh = pressure_to_altitude(101325.0 - 12.0) - pressure_to_altitude(101325.0)
    close(
        (
            "height of a 12 Pa drop at sea level",
            "высота, на которую давление у моря падает на 12 Па",
        ),
        dh,
        1.0,
        0.05,
        "m",
    )


def test_above_reference_level_uses_p0():
    # 1000 m above a 1000 hPa level: the same pressure ratio as the ISA table.
    p = 100000.0 * 89874.6 / 101325.0
    close(
        ("altitude above a 1000 hPa level", "высота над уровнем 1000 гПа"),
        pressure_to_altitude(p, p0_pa=100000.0),
        1000.0,
        1.0,
        "m",
    )


def test_below_sea_level_is_negative():
    close(
        ("altitude at 1050 hPa", "высота при 1050 гПа"),
        pressure_to_altitude(105000.0),
        -301.5,
        1.0,
        "m",
    )


def test_list_input():
    got = pressure_to_altitude([101325.0, 89874.6])
    close(("altitude of a list", "высоты для списка"), np.asarray(got), [0.0, 1000.0], 1.0, "m")


def test_hpa_to_pa_on_other_values():
    close(
        ("850 hPa and 1013.25 hPa in Pa", "850 гПа и 1013,25 гПа в Па"),
        student("altitude").hpa_to_pa([850.0, 1013.25]),
        [85000.0, 101325.0],
        1e-9,
        "Pa",
    )
