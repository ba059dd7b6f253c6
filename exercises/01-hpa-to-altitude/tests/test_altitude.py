"""Public tests of exercise 01, against the ISA tables (ISO 2533:1975)."""

import numpy as np

from imukit.course.expect import close, num
from imukit.course.student import student

altitude = student("altitude")
hpa_to_pa = altitude.hpa_to_pa
pressure_to_altitude = altitude.pressure_to_altitude

# Geopotential altitude (m) and pressure (Pa) of the standard atmosphere.
ISA = [(0.0, 101325.0), (500.0, 95460.8), (1000.0, 89874.6), (2000.0, 79495.2), (5000.0, 54019.9)]


def test_hpa_to_pa():
    close(
        ("hpa_to_pa(1013.25 hPa)", "hpa_to_pa для 1013,25 гПа"),
        hpa_to_pa(1013.25),
        101325.0,
        1e-6,
        "Pa",
    )


def test_sea_level_is_zero():
    close(
        ("altitude at p = p0", "высота при p = p0"), pressure_to_altitude(101325.0), 0.0, 1e-6, "m"
    )
    # and only there: 1 hPa less is about 8.3 m up, 1 hPa more as far down (near sea level
    # the pressure falls by ρ0·g = 1.225 kg/m³ · 9.80665 m/s² ≈ 12 Pa per metre)
    metres = 100.0 / (1.225 * 9.80665)
    close(
        ("altitude at 1012.25 hPa", "высота при 1012,25 гПа"),
        pressure_to_altitude(101225.0),
        metres,
        0.05,
        "m",
    )
    close(
        ("altitude at 1014.25 hPa", "высота при 1014,25 гПа"),
        pressure_to_altitude(101425.0),
        -metres,
        0.05,
        "m",
    )


def test_isa_table():
    for h, p in ISA:
        close(
            (f"altitude at {p / 100:.2f} hPa", f"высота при {num(p / 100, '.2f')} гПа"),
            pressure_to_altitude(p),
            h,
            1.0,
            "m",
        )


def test_arrays_work_element_by_element():
    p = np.array([p for _, p in ISA])
    close(
        ("altitude of an array of pressures", "высоты для массива давлений"),
        pressure_to_altitude(p),
        [h for h, _ in ISA],
        1.0,
        "m",
    )


def test_reference_pressure_moves_the_zero():
    # A weather report gives p0 = 1000 hPa: a reading of 1000 hPa is then 0 m,
    # and the ISA's 500 m pressure ratio is 500 m above that level.
    close(
        ("altitude at p = p0 = 1000 hPa", "высота при p = p0 = 1000 гПа"),
        pressure_to_altitude(100000.0, p0_pa=100000.0),
        0.0,
        1e-6,
        "m",
    )
    close(
        ("altitude 500 m above a 1000 hPa level", "высота 500 м над уровнем 1000 гПа"),
        pressure_to_altitude(100000.0 * 95460.8 / 101325.0, p0_pa=100000.0),
        500.0,
        1.0,
        "m",
    )
