"""Exercise 02: turn the BMP280's raw temperature reading into °C.

The chip gives a 20-bit raw value adc_T and stores factory trimming constants
dig_T1 (unsigned), dig_T2, dig_T3 (signed) in its memory. The datasheet
(Bosch BST-BMP280-DS001, section 3.11.3) compensates it in 32-bit integers:

    var1   = (((adc_T >> 3) - (dig_T1 << 1)) * dig_T2) >> 11
    var2   = (((((adc_T >> 4) - dig_T1) * ((adc_T >> 4) - dig_T1)) >> 12) * dig_T3) >> 14
    t_fine = var1 + var2
    T      = (t_fine * 5 + 128) >> 8          # in units of 0.01 °C

t_fine is kept: the pressure compensation needs it.

По-русски: переведите сырое показание температуры BMP280 в °C так, как это делает
целочисленный код из технического описания (формулы выше). t_fine верните вместе с температурой: он
нужен для компенсации давления.
"""


def compensate_temperature(adc_T: int, dig_T1: int, dig_T2: int, dig_T3: int) -> tuple[float, int]:
    """Return (temperature in °C, t_fine) for one raw reading, exactly as the datasheet's integer code."""
    # TODO: follow the four lines of the module docstring with Python integers
    # (>> on Python ints is an arithmetic shift, like C's on signed values),
    # then return T / 100 as a float together with t_fine.
    raise NotImplementedError("TODO: compensate_temperature")
