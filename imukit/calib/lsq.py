"""Generic least-squares tools of the calibration fits: an optimiser and the sphere fits.

They live here, below every fit, so that accel, mag and the guided capture share one copy.
"""

from __future__ import annotations

import numpy as np

from imukit.errors import CalibrationError


def levenberg_marquardt(
    fun, p0: np.ndarray, max_iter: int = 100, tol: float = 1e-12
) -> tuple[np.ndarray, np.ndarray, int]:
    """Minimise Σ r(p)²; ``fun(p) -> (r (n,), J (n, m))``. Returns (p, J at p, iterations)."""
    p = np.asarray(p0, float).copy()
    r, J = fun(p)
    cost = r @ r
    lam = 1e-3
    it = 0
    for it in range(1, max_iter + 1):
        JtJ = J.T @ J
        g = J.T @ r
        dscale = np.maximum(np.diag(JtJ), 1e-30)
        while True:
            step = np.linalg.solve(JtJ + lam * np.diag(dscale), -g)
            r_new, J_new = fun(p + step)
            c_new = r_new @ r_new
            if np.isfinite(c_new) and c_new <= cost:
                break
            lam *= 10.0
            if lam > 1e12:
                return p, J, it
        done = cost - c_new <= tol * max(cost, 1e-300) or np.linalg.norm(step) <= 1e-12 * (
            np.linalg.norm(p) + 1e-12
        )
        p, r, J, cost = p + step, r_new, J_new, c_new
        lam = max(lam / 10.0, 1e-12)
        if done:
            break
    return p, J, it


def numerical_jacobian(fun, p: np.ndarray, r0: np.ndarray) -> np.ndarray:
    J = np.empty((len(r0), len(p)))
    for i in range(len(p)):
        h = 1e-7 * max(abs(p[i]), 1e-3)
        dp = p.copy()
        dp[i] += h
        J[:, i] = (fun(dp) - r0) / h
    return J


def sqrtm_spd(A: np.ndarray) -> np.ndarray:
    w, V = np.linalg.eigh((A + A.T) / 2)
    if np.any(w <= 0):
        raise CalibrationError(
            "the fitted surface is not an ellipsoid; rotate the board through more orientations",
            ru="подогнанная поверхность — не эллипсоид; поворачивайте плату в большем числе ориентаций",
        )
    return (V * np.sqrt(w)) @ V.T


def sphere_algebraic(m: np.ndarray) -> tuple[np.ndarray, float]:
    """Linear sphere fit |x|² = 2x·c + d of points m (n, 3): centre c (3,) and radius r, same units.

    The one algebraic sphere fit of imukit: the magnetometer's hard iron, the start of the
    orientation-free accelerometer fit, the guided capture's coverage gauge.
    """
    A = np.hstack([2 * m, np.ones((len(m), 1))])
    sol, _, rank, _ = np.linalg.lstsq(A, (m**2).sum(axis=1), rcond=None)
    c = sol[:3]
    r2 = sol[3] + c @ c
    if rank < 4 or not r2 > 0:
        raise CalibrationError(
            "the readings do not lie on a sphere around any centre; record them in more orientations",
            ru="показания не лежат на сфере ни с каким центром; запишите их в большем числе ориентаций",
        )
    return c, float(np.sqrt(r2))


def refine_sphere(m: np.ndarray, c0: np.ndarray, r0: float) -> tuple[np.ndarray, float, np.ndarray]:
    """Geometric sphere fit: minimise Σ(|x − c| − R)²; returns (c, R, J)."""

    def fun(p):
        d = m - p[:3]
        nd = np.linalg.norm(d, axis=1)
        J = np.hstack([-d / nd[:, None], -np.ones((len(m), 1))])
        return nd - p[3], J

    p, J, _ = levenberg_marquardt(fun, np.concatenate([c0, [r0]]), max_iter=50, tol=1e-14)
    return p[:3], float(p[3]), J


def determined_directions(
    J: np.ndarray, sigma: float, tol: float, min_ratio: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """Split parameter space by what the data determine: (V_kept (m, k), V_dropped (m, m−k)).

    A direction v_i of the SVD of the Jacobian J (n, m) is determined when its standard error
    σ / s_i (σ the per-sample residual) is below ``tol`` (in the parameters' units) and the data
    constrain it at least ``min_ratio`` as strongly as the best one (s_i ≥ min_ratio · s_1): real
    residuals are not white, so the standard error alone trusts a weak direction too much.
    """
    # all m right singular vectors, never the (n, n) left ones: n is the sample count
    _, s, vt = np.linalg.svd(J, full_matrices=J.shape[0] < J.shape[1])
    s = np.concatenate([s, np.zeros(vt.shape[0] - len(s))])
    keep = (s * tol > sigma) & (s >= min_ratio * s[0])
    return vt[keep].T, vt[~keep].T


def gauss_newton_in(fun, p0: np.ndarray, V: np.ndarray, max_iter: int = 50) -> np.ndarray:
    """Minimise Σ r(p)² over p = p0 + V·a only: the directions outside V keep p0's value.

    ``fun(p) -> (r (n,), J (n, m))``; a Levenberg–Marquardt on the coefficients a.
    """
    if V.shape[1] == 0:
        return np.asarray(p0, float).copy()

    def sub(a):
        r, J = fun(p0 + V @ a)
        return r, J @ V

    a, _, _ = levenberg_marquardt(sub, np.zeros(V.shape[1]), max_iter=max_iter, tol=1e-14)
    return p0 + V @ a
