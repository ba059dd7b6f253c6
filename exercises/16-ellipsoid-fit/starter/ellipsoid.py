"""Exercise 16: magnetometer calibration by an ellipsoid fit.

Turned through all orientations, an ideal magnetometer draws a sphere of radius |B|.
Hard iron moves its centre; soft iron and scale errors stretch it into an ellipsoid

    (m − c)ᵀ A (m − c) = 1,   A symmetric positive definite.

Expanded, the ellipsoid is linear in 9 unknowns p:

    p0·x² + p1·y² + p2·z² + 2p3·xy + 2p4·xz + 2p5·yz + 2p6·x + 2p7·y + 2p8·z = 1

with A' = [[p0, p3, p4], [p3, p1, p5], [p4, p5, p2]] and v = (p6, p7, p8):
c = −A'⁻¹ v, and A = A' / (1 + cᵀ A' c). The correction W = A^(1/2) (the symmetric
square root) maps the ellipsoid onto the unit sphere: |W (m − c)| = 1.

По-русски: откалибруйте магнитометр аппроксимацией эллипсоидом: найдите его центр (жёсткое
железо) и матрицу W, которая превращает эллипсоид обратно в сферу (мягкое железо и
масштабы).
"""

import numpy as np


def fit_ellipsoid(mag):
    """Centre c (3,) and correction W (3, 3) from readings mag (N, 3) spread over all orientations."""
    # TODO: 1) the (N, 9) design matrix of the docstring; solve D · p = 1 by least squares;
    # 2) A' and v from p, the centre c; 3) A = A' / (1 + c @ A' @ c);
    # 4) W = V · diag(√λ) · Vᵀ from np.linalg.eigh(A).
    raise NotImplementedError("TODO: fit_ellipsoid")


def calibrate(mag, centre, w, field):
    """Corrected readings (N, 3): W (m − c), scaled to the field strength `field` (unit of mag)."""
    # TODO: subtract the centre from each row, multiply each row by W, scale.
    raise NotImplementedError("TODO: calibrate")
