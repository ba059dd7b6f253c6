"""Public tests of exercise 02, against the worked example of the BMP280 datasheet."""

from imukit.course.expect import close, true
from imukit.course.student import student

compensate_temperature = student("bmp280").compensate_temperature

# Datasheet table "Compensation formula example": trimming constants and one reading.
TRIM = dict(dig_T1=27504, dig_T2=26435, dig_T3=-1000)
ADC_T = 519888


def test_datasheet_example_temperature():
    t, _ = compensate_temperature(ADC_T, **TRIM)
    close(
        ("temperature of the datasheet example", "температура из примера в техническом описании"),
        t,
        25.08,
        0.005,
        "°C",
    )


def test_datasheet_example_t_fine():
    _, t_fine = compensate_temperature(ADC_T, **TRIM)
    close(
        ("t_fine of the datasheet example", "t_fine из примера в техническом описании"),
        t_fine,
        128422,
        0.5,
    )
    true(
        ("t_fine is an integer", "t_fine должно быть целым"),
        isinstance(t_fine, int),
        (f"got {type(t_fine).__name__}", f"а получен {type(t_fine).__name__}"),
    )


def test_warmer_reads_higher():
    # A larger raw value means a warmer die (dig_T2 > 0): about 0.32 mK per raw count here.
    t1, _ = compensate_temperature(ADC_T, **TRIM)
    t2, _ = compensate_temperature(ADC_T + 2000, **TRIM)
    close(
        (
            "temperature change for +2000 raw counts",
            "изменение температуры на +2000 сырых отсчётов",
        ),
        t2 - t1,
        0.63,
        0.02,
        "°C",
    )
