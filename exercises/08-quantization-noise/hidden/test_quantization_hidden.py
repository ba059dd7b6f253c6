"""Instructor tests of exercise 08."""

import numpy as np

from imukit.course.expect import close
from imukit.course.student import student

quantization = student("quantization")
quantization_noise_std = quantization.quantization_noise_std
quantize = quantization.quantize


def test_keeps_shape_and_exact_values():
    x = np.array([[0.0, 0.5001], [-0.4999, 1.0]])
    close(
        ("quantize to 1", "квантование с шагом 1"),
        quantize(x, 1.0),
        [[0.0, 1.0], [0.0, 1.0]],
        1e-12,
    )


def test_scales_with_the_step():
    close(
        ("std for a 16-bit ±2 g ADC", "СКО для 16-битного АЦП на ±2 g"),
        quantization_noise_std(4 * 9.80665 / 65536),
        4 * 9.80665 / 65536 / np.sqrt(12),
        1e-15,
        "m/s²",
    )
