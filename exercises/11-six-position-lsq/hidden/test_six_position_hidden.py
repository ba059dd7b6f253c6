"""Instructor tests of exercise 11: the fit is exact without noise, and C holds Z."""

import numpy as np
from test_six_position import FACES, M, S, Z

from imukit.course.expect import close
from imukit.course.student import student

six_position = student("six_position")
apply_c = six_position.apply_c
fit_c = six_position.fit_c

TRUE = np.repeat(FACES, 3, axis=0)
RAW = TRUE @ np.linalg.inv(M).T * S + Z


def test_exact_without_noise():
    close(
        ("calibrated noise-free readings", "калиброванные показания без шума"),
        apply_c(fit_c(RAW, TRUE), RAW),
        TRUE,
        1e-9,
        "m/s²",
    )


def test_offset_maps_to_zero():
    # The raw reading equal to Z is a zero true acceleration.
    c = fit_c(RAW, TRUE)
    close(
        ("calibrated value of the zero offset", "калиброванное значение смещения нуля"),
        apply_c(c, Z[None, :])[0],
        [0, 0, 0],
        1e-9,
        "m/s²",
    )
    close(
        ("calibrated reading of the first face", "калиброванное показание первого положения"),
        apply_c(c, RAW[:1])[0],
        TRUE[0],
        1e-9,
        "m/s²",
    )


def test_c_is_laid_out_as_in_the_lecture():
    # Ã = [a, 1]·C: the rows of C multiply x, y, z and the last row is what a zero reading becomes.
    c = np.asarray(fit_c(RAW, TRUE))
    close(("shape of C", "размер C"), c.shape, (4, 3), 0)
    close(
        (
            "last row of C: a zero raw reading, calibrated",
            "последняя строка C: калиброванный нулевой отсчёт",
        ),
        c[3],
        -(Z / S) @ M.T,  # from Ã = ((a − Z) / S)·Mᵀ, worked out here rather than by apply_c
        1e-9,
        "m/s²",
    )
    close(
        ("C against [a, 1]·C = Ã", "C относительно [a, 1]·C = Ã"),
        np.column_stack([RAW, np.ones(len(RAW))]) @ c,
        TRUE,
        1e-9,
        "m/s²",
    )
