"""Mahony's explicit complementary filter.

Mahony, Hamel, Pflimlin, "Nonlinear complementary filters on the special orthogonal
group", IEEE TAC 53(5), 2008. The error is e = â × v̂ (+ m̂ × ŵ), v̂ and ŵ the gravity and
field directions the estimate predicts in the body frame; the gyro is corrected by
Kp·e. The paper's integral term, −∫Ki·e dt, is a gyro bias estimate: here it is the
shared in-motion bias update (``motion_bias_ki``; the field term only where the field
is trusted, so a magnetic disturbance cannot wind it up), beside the shared at-rest one.
"""

from __future__ import annotations

import dataclasses

from imukit.fusion.base import FilterSettings, OrientationFilter, rotate_first_order


@dataclasses.dataclass
class MahonySettings(FilterSettings):
    """Mahony's proportional gain plus the common settings (FilterSettings)."""

    kp: float = 1.6
    """Proportional gain, rad/s per unit error (the correction bandwidth; tuned on nine BROAD
    trials, benchmarks/fusion_broad.md: high, because the accelerometer it corrects toward is
    already low-passed, ``acc_tau_s``)."""
    mag_weight: float = 0.25
    """The field's weight beside gravity's (tuned likewise): the heading gain is kp·mag_weight."""


class Mahony(OrientationFilter):
    """Mahony's filter; its integral term is the shared bias estimate (``bias``)."""

    name = "mahony"
    teaching = True
    Settings = MahonySettings

    def _correct(self, g, a, na, acc_ok, m, wm, dt, gain, init, xp) -> None:
        q0, q1, q2, q3 = q = self.s.q
        ax, ay, az = a
        # Estimated gravity direction in the body frame (third row of R).
        vx, vy, vz = self._up_again(q)  # 2(q1q3 − q0q2), 2(q0q1 + q2q3), 1 − 2(q1² + q2²)
        ex = ay * vz - az * vy
        ey = az * vx - ax * vz
        ez = ax * vy - ay * vx
        if m is not None:  # zero where rejected: no field error there
            mx, my, mz = m
            r00 = 1.0 - 2.0 * (q2 * q2 + q3 * q3)
            r01 = 2.0 * (q1 * q2 - q0 * q3)
            r02 = 2.0 * (q1 * q3 + q0 * q2)
            r10 = 2.0 * (q1 * q2 + q0 * q3)
            r11 = 1.0 - 2.0 * (q1 * q1 + q3 * q3)
            r12 = 2.0 * (q2 * q3 - q0 * q1)
            hx = r00 * mx + r01 * my + r02 * mz
            hy = r10 * mx + r11 * my + r12 * mz
            hz = vx * mx + vy * my + vz * mz
            bx = xp.sqrt(hx * hx + hy * hy)
            # Predicted field direction in the body frame: Rᵀ·[bx, 0, hz].
            wx = bx * r00 + hz * vx
            wy = bx * r01 + hz * vy
            wz = bx * r02 + hz * vz
            ex = ex + (my * wz - mz * wy)
            ey = ey + (mz * wx - mx * wz)
            ez = ez + (mx * wy - my * wx)
        if not init:
            self._motion_bias((ex, ey, ez), acc_ok, dt, xp)
        kp = self.settings.kp * gain * acc_ok  # no correction where the acc is not trusted
        gx, gy, gz = g
        self.s.q = rotate_first_order(q, gx + kp * ex, gy + kp * ey, gz + kp * ez, dt, xp)
