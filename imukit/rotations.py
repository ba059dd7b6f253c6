"""Quaternions and rotation matrices, one convention for the whole library.

Hamilton quaternions, scalar first ``[w, x, y, z]``; a quaternion ``q`` rotates a
body-frame vector into the navigation frame (ENU, z up): ``v_nav = q ⊗ v_body ⊗ q*``.
Arrays broadcast: a single quaternion is (4,), a series is (N, 4).

Euler angles are the aerospace Z-Y-X sequence, R = Rz(yaw)·Ry(pitch)·Rx(roll),
with yaw measured about the ENU up axis, counter-clockwise from east.
``heading`` is the compass heading of the body x axis, clockwise from north.
"""

from __future__ import annotations

import numpy as np

IDENTITY = np.array([1.0, 0.0, 0.0, 0.0])


def normalize(q: np.ndarray) -> np.ndarray:
    """Unit quaternion(s), sign chosen so that w >= 0."""
    q = np.asarray(q, dtype=float)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return np.where(q[..., :1] < 0, -q, q)


def multiply(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Hamilton product p ⊗ q, broadcasting over leading axes."""
    p = np.asarray(p, dtype=float)
    q = np.asarray(q, dtype=float)
    pw, px, py, pz = p[..., 0], p[..., 1], p[..., 2], p[..., 3]
    qw, qx, qy, qz = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    # written into one array (np.stack of four took twice as long on the few quaternions the
    # ZUPT filter multiplies per step); the same products in the same order
    out = np.empty(np.broadcast_shapes(p.shape, q.shape))
    out[..., 0] = pw * qw - px * qx - py * qy - pz * qz
    out[..., 1] = pw * qx + px * qw + py * qz - pz * qy
    out[..., 2] = pw * qy - px * qz + py * qw + pz * qx
    out[..., 3] = pw * qz + px * qy - py * qx + pz * qw
    return out


def conjugate(q: np.ndarray) -> np.ndarray:
    """q* (the inverse of a unit quaternion)."""
    q = np.asarray(q, dtype=float)
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def to_matrix(q: np.ndarray) -> np.ndarray:
    """Rotation matrix (..., 3, 3) with v_nav = R @ v_body."""
    q = np.asarray(q, dtype=float)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    R = np.empty(q.shape[:-1] + (3, 3))  # filled in place: nested np.stack was 2-3x slower
    R[..., 0, 0] = 1 - 2 * (y * y + z * z)
    R[..., 0, 1] = 2 * (x * y - w * z)
    R[..., 0, 2] = 2 * (x * z + w * y)
    R[..., 1, 0] = 2 * (x * y + w * z)
    R[..., 1, 1] = 1 - 2 * (x * x + z * z)
    R[..., 1, 2] = 2 * (y * z - w * x)
    R[..., 2, 0] = 2 * (x * z - w * y)
    R[..., 2, 1] = 2 * (y * z + w * x)
    R[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return R


def from_matrix(R: np.ndarray) -> np.ndarray:
    """Quaternion(s) from rotation matrices (..., 3, 3); robust for every angle."""
    R = np.asarray(R, dtype=float)
    m00, m11, m22 = R[..., 0, 0], R[..., 1, 1], R[..., 2, 2]
    # Four candidate formulas; take, per matrix, the one with the largest divisor.
    cands = np.stack(
        [
            np.stack(
                [
                    1 + m00 + m11 + m22,
                    R[..., 2, 1] - R[..., 1, 2],
                    R[..., 0, 2] - R[..., 2, 0],
                    R[..., 1, 0] - R[..., 0, 1],
                ],
                -1,
            ),
            np.stack(
                [
                    R[..., 2, 1] - R[..., 1, 2],
                    1 + m00 - m11 - m22,
                    R[..., 0, 1] + R[..., 1, 0],
                    R[..., 0, 2] + R[..., 2, 0],
                ],
                -1,
            ),
            np.stack(
                [
                    R[..., 0, 2] - R[..., 2, 0],
                    R[..., 0, 1] + R[..., 1, 0],
                    1 - m00 + m11 - m22,
                    R[..., 1, 2] + R[..., 2, 1],
                ],
                -1,
            ),
            np.stack(
                [
                    R[..., 1, 0] - R[..., 0, 1],
                    R[..., 0, 2] + R[..., 2, 0],
                    R[..., 1, 2] + R[..., 2, 1],
                    1 - m00 - m11 + m22,
                ],
                -1,
            ),
        ],
        axis=-2,
    )
    diag = np.stack(
        [1 + m00 + m11 + m22, 1 + m00 - m11 - m22, 1 - m00 + m11 - m22, 1 - m00 - m11 + m22], -1
    )
    best = np.argmax(diag, axis=-1)
    q = np.take_along_axis(cands, best[..., None, None], axis=-2)[..., 0, :]
    return normalize(q)


def rotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Rotate body vectors ``v`` (..., 3) into the navigation frame by ``q``."""
    q = np.asarray(q, dtype=float)
    v = np.asarray(v, dtype=float)
    w = q[..., :1]
    u = q[..., 1:]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def rotate_inverse(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Rotate navigation-frame vectors into the body frame (by q*)."""
    return rotate(conjugate(q), v)


def from_axis_angle(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Quaternion for a rotation by ``angle`` (rad) about ``axis`` (need not be unit)."""
    axis = np.asarray(axis, dtype=float)
    angle = np.asarray(angle, dtype=float)
    n = np.linalg.norm(axis, axis=-1, keepdims=True)
    axis = axis / np.where(n == 0, 1.0, n)
    half = 0.5 * angle[..., None]
    return np.concatenate([np.cos(half), np.sin(half) * axis], axis=-1)


def tilt_to_up(v: np.ndarray) -> np.ndarray:
    """The shortest rotation (4,) that turns the vector ``v`` (3,) onto +z (ENU up): a tilt
    about a horizontal axis, no turn about the vertical; ``v`` straight down turns by π about x."""
    u = np.asarray(v, dtype=float)
    u = u / np.linalg.norm(u)
    s = float(np.hypot(u[0], u[1]))
    if s < 1e-12:
        return IDENTITY.copy() if u[2] > 0 else np.array([0.0, 1.0, 0.0, 0.0])
    axis = np.array([u[1], -u[0], 0.0])  # u × z
    return from_axis_angle(axis, np.array(np.arctan2(s, u[2])))


def from_rotvec(rv: np.ndarray) -> np.ndarray:
    """Quaternion from rotation vectors (..., 3), angle = |rv| in rad; exact near zero."""
    rv = np.asarray(rv, dtype=float)
    angle = np.linalg.norm(rv, axis=-1, keepdims=True)
    half = 0.5 * angle
    # sin(x/2)/x with its series near 0, so tiny rotations stay exact
    small = angle < 1e-8
    k = np.where(small, 0.5 - angle**2 / 48.0, np.sin(half) / np.where(small, 1.0, angle))
    return np.concatenate([np.cos(half), k * rv], axis=-1)


def to_rotvec(q: np.ndarray) -> np.ndarray:
    """Rotation vectors (..., 3) from quaternions; angle in [0, π]."""
    q = normalize(q)
    s = np.linalg.norm(q[..., 1:], axis=-1, keepdims=True)
    angle = 2.0 * np.arctan2(s, q[..., :1])
    small = s < 1e-12
    k = np.where(small, 2.0, angle / np.where(small, 1.0, s))
    return k * q[..., 1:]


def angle_between(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """The angle (rad) of the rotation that takes p to q: the attitude error."""
    d = np.abs(np.sum(normalize(p) * normalize(q), axis=-1))
    return 2.0 * np.arccos(np.clip(d, -1.0, 1.0))


def from_euler(roll, pitch, yaw) -> np.ndarray:
    """Quaternion from Z-Y-X Euler angles (rad): R = Rz(yaw)·Ry(pitch)·Rx(roll)."""
    roll, pitch, yaw = (np.asarray(a, dtype=float) for a in (roll, pitch, yaw))
    cr, sr = np.cos(roll / 2), np.sin(roll / 2)
    cp, sp = np.cos(pitch / 2), np.sin(pitch / 2)
    cy, sy = np.cos(yaw / 2), np.sin(yaw / 2)
    return np.stack(
        [
            cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
        ],
        axis=-1,
    )


def to_euler(q: np.ndarray) -> np.ndarray:
    """Z-Y-X Euler angles (..., 3) = (roll, pitch, yaw) in rad."""
    q = np.asarray(q, dtype=float)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = np.moveaxis(q, -1, 0)
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0))
    yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return np.stack([roll, pitch, yaw], axis=-1)


def heading(q: np.ndarray) -> np.ndarray:
    """Compass heading (rad, [0, 2π)) of the body x axis: 0 = north, π/2 = east."""
    yaw = to_euler(q)[..., 2]
    return np.mod(np.pi / 2 - yaw, 2 * np.pi)


def integrate_rate(q0: np.ndarray, gyr: np.ndarray, dt: np.ndarray | float) -> np.ndarray:
    """Integrate body angular rate (N, 3) rad/s from q0; returns (N+1, 4) quaternions.

    Each step right-multiplies by the rotation of ω·dt (exact for a rate that is constant
    over the step). The product is sequential, so the loop runs on plain floats.
    """
    gyr = np.asarray(gyr, dtype=float)
    dt = np.broadcast_to(np.asarray(dt, dtype=float), gyr.shape[:1])
    steps = from_rotvec(gyr * dt[:, None]).tolist()
    out = np.empty((len(gyr) + 1, 4))
    w, x, y, z = (float(c) for c in np.asarray(q0, dtype=float))
    out[0] = (w, x, y, z)
    rows = [None] * len(steps)
    for i, (sw, sx, sy, sz) in enumerate(steps):
        w, x, y, z = (
            w * sw - x * sx - y * sy - z * sz,
            w * sx + x * sw + y * sz - z * sy,
            w * sy - x * sz + y * sw + z * sx,
            w * sz + x * sy - y * sx + z * sw,
        )
        rows[i] = (w, x, y, z)
    if rows:
        out[1:] = rows
    return out / np.linalg.norm(out, axis=-1, keepdims=True)
