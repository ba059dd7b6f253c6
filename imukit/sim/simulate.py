"""Run a board model through a motion: the recording it would make and the truth.

``simulate(motion, imu)`` samples the motion's analytic kinematics at ``rate_hz``,
adds the Earth (gravity, field, pressure), and passes the true body-frame inputs
through each sensor's error model. Returns (Recording, Truth).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from imukit.errors import ImukitError
from imukit.recording import Recording
from imukit.sensors.models import IMUModel
from imukit.sensors.presets import imu as make_imu
from imukit.sim.earth import Earth
from imukit.sim.motions import Motion, Segment
from imukit.sim.motions import get as get_motion


@dataclass
class Truth:
    """What really happened, sample by sample (SI units).

    t (N,) s; q (N, 4) body -> ENU; omega (N, 3) body rad/s; specific_force (N, 3) body
    m/s² (what an ideal accelerometer reads); accel_nav, vel, pos (N, 3) ENU (m/s², m/s,
    m); mag (N, 3) body µT (the Earth's field, before hard/soft iron and sensor errors);
    temp (N,) °C; pressure (N,) Pa; altitude (N,) m above sea level; segments: the
    motion's labelled static faces, turns and moves; gravity m/s² and field_nav µT.
    """

    t: np.ndarray
    q: np.ndarray
    omega: np.ndarray
    specific_force: np.ndarray
    accel_nav: np.ndarray
    vel: np.ndarray
    pos: np.ndarray
    mag: np.ndarray
    temp: np.ndarray
    pressure: np.ndarray
    altitude: np.ndarray
    segments: list[Segment] = field(default_factory=list)
    gravity: float = 0.0
    field_nav: np.ndarray | None = None

    def __len__(self) -> int:
        return len(self.t)

    def segments_of(self, kind: str) -> list[Segment]:
        """The segments of one kind ("static", "turn", "move")."""
        return [s for s in self.segments if s.kind == kind]

    def mask(self, segment: Segment, margin: float = 0.0) -> np.ndarray:
        """Boolean mask of the samples inside a segment, trimmed by ``margin`` s at both ends."""
        return (self.t >= segment.t0 + margin) & (self.t < segment.t1 - margin)


BLOCK = 1 << 15
"""Samples per block when computing the truth (keeps the temporaries in cache)."""


def truth_of(motion: Motion, t: np.ndarray, earth: Earth | None = None) -> Truth:
    """The ground truth of ``motion`` at times ``t`` (s) on ``earth``."""
    earth = Earth() if earth is None else earth
    t = np.asarray(t, dtype=float)
    n = len(t)
    # np.zeros maps zero pages lazily: the arrays a rest leaves at zero are never written
    out = {name: np.zeros((n, 3)) for name in ("omega", "acc", "vel", "pos")}
    out.update(q=np.empty((n, 4)), f=np.empty((n, 3)), mag=np.empty((n, 3)))
    temp = np.empty(n)
    altitude = np.empty(n)
    pressure = np.empty(n)
    for a in range(0, n, BLOCK):
        e = min(a + BLOCK, n)
        _truth_block(motion.kinematics(t[a:e]), earth, slice(a, e), out, temp, altitude, pressure)
    return Truth(
        t=t,
        q=out["q"],
        omega=out["omega"],
        specific_force=out["f"],
        accel_nav=out["acc"],
        vel=out["vel"],
        pos=out["pos"],
        mag=out["mag"],
        temp=temp,
        pressure=pressure,
        altitude=altitude,
        segments=list(motion.segments),
        gravity=earth.gravity,
        field_nav=earth.field_nav,
    )


def _to_body(q: np.ndarray, vectors: list, out: list) -> None:
    """out[k][:] = Rᵀ·vectors[k] for the rotations q (m, 4); each vector (3,) or (m, 3), ENU.

    The rotation matrix of rotations.to_matrix, one entry at a time on contiguous
    columns: (m, 3, 3) stacks and fancy indexing cost more than the arithmetic.
    """
    qc = np.ascontiguousarray(q.T)
    qc /= np.sqrt(qc[0] * qc[0] + qc[1] * qc[1] + qc[2] * qc[2] + qc[3] * qc[3])
    w, x, y, z = qc
    xx, yy, zz = x * x, y * y, z * z
    xy, xz, yz, wx, wy, wz = x * y, x * z, y * z, w * x, w * y, w * z
    R = (
        (1 - 2 * (yy + zz), 2 * (xy - wz), 2 * (xz + wy)),
        (2 * (xy + wz), 1 - 2 * (xx + zz), 2 * (yz - wx)),
        (2 * (xz - wy), 2 * (yz + wx), 1 - 2 * (xx + yy)),
    )
    for v, o in zip(vectors, out, strict=True):
        cols = [v[i] for i in range(3)] if np.ndim(v) == 1 else [v[:, i] for i in range(3)]
        for j in range(3):
            o[:, j] = R[0][j] * cols[0] + R[1][j] * cols[1] + R[2][j] * cols[2]


def _truth_block(k, earth: Earth, sl: slice, out: dict, temp, altitude, pressure) -> None:
    g_nav, b_nav = earth.gravity_nav, earth.field_nav
    moves = {name: arr.any() for name, arr in (("acc", k.acc), ("vel", k.vel), ("pos", k.pos))}
    for name, moving in moves.items():
        if moving:
            out[name][sl] = getattr(k, name)
    out["q"][sl] = k.q
    spin = earth.earth_rate
    w = out["omega"][sl]
    if not moves["acc"] and not moves["pos"] and (k.q == k.q[0]).all():
        # one pose for the whole block (a rest): rotate once and spread the result
        f1, b1, r1 = np.empty((1, 3)), np.empty((1, 3)), np.empty((1, 3))
        _to_body(k.q[:1], [-g_nav, b_nav, earth.rate_nav], [f1, b1, r1])
        out["f"][sl] = f1
        out["mag"][sl] = b1
        if spin:
            w[:] = r1
    else:
        vecs = [k.acc - g_nav if moves["acc"] else -g_nav, b_nav]
        outs = [out["f"][sl], out["mag"][sl]]
        if spin:
            vecs.append(earth.rate_nav)
            outs.append(w)
        _to_body(k.q, vecs, outs)
    if k.omega.any():
        w += k.omega
    temp[sl] = k.temp
    if moves["pos"]:
        h = earth.altitude_m + k.pos[:, 2]
        altitude[sl] = h
        pressure[sl] = earth.pressure(h)
    else:
        altitude[sl] = earth.altitude_m
        pressure[sl] = earth.pressure(earth.altitude_m)


def simulate(
    motion: Motion | str,
    imu: IMUModel | str = "course",
    rate_hz: float = 100.0,
    duration: float | None = None,
    rng=None,
    earth: Earth | None = None,
    supply_v=None,
    on_progress=None,
) -> tuple[Recording, Truth]:
    """Simulate ``imu`` (a model or a board name) going through ``motion`` (or a motion name).

    Samples at t = 0, 1/rate_hz, ... < duration (default: the motion's). ``rng`` seeds
    the noise (int, Generator or None); ``supply_v`` (V, scalar or (N,)) overrides the
    board's supply; ``on_progress(done, total)`` is called after each stage (truth, then
    each sensor). Returns the Recording (channels of the board, SI) and the Truth.
    Recording.meta: sample_rate_hz, source "sim:<board>", seed, motion, motion_params,
    imu (the error parameters that are on), earth.
    """
    if isinstance(motion, str):
        motion = get_motion(motion)
    if isinstance(imu, str):
        imu = make_imu(imu)
    if not rate_hz or not 0 < rate_hz < np.inf:  # nan and inf too
        raise ImukitError(
            "the sample rate must be positive (Hz)",
            ru="частота дискретизации должна быть положительной (Гц)",
        )
    duration = motion.duration if duration is None else float(duration)
    if not 0 < duration < np.inf:
        raise ImukitError(
            "the duration must be positive (seconds)",
            ru="длительность должна быть положительной (секунды)",
        )
    n = int(np.ceil(duration * rate_hz - 1e-9))
    t = np.arange(n) / rate_hz
    earth = Earth() if earth is None else earth
    total = 1 + len(imu.sensors())
    truth = truth_of(motion, t, earth)
    if on_progress is not None:
        on_progress(1, total)
    seed = rng if isinstance(rng, (int, np.integer)) else None
    gen = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    out = imu.measure(
        1.0 / rate_hz,
        gen,
        specific_force=truth.specific_force,
        omega=truth.omega,
        field=truth.mag,
        pressure=truth.pressure,
        temp=truth.temp,
        supply_v=supply_v,
        on_sensor=None if on_progress is None else (lambda k: on_progress(1 + k, total)),
    )
    meta = {
        "sample_rate_hz": float(rate_hz),
        "source": f"sim:{imu.name}",
        "seed": None if seed is None else int(seed),
        "motion": motion.name,
        "motion_params": _jsonable(motion.params),
        "imu": imu.to_dict(),
        "earth": earth.to_dict(),
    }
    return Recording(t, meta=meta, **out), truth


def _jsonable(d):
    if isinstance(d, dict):
        return {k: _jsonable(v) for k, v in d.items()}
    if isinstance(d, (list, tuple)):
        return [_jsonable(v) for v in d]
    if isinstance(d, np.ndarray):
        return d.tolist()
    if isinstance(d, np.generic):
        return d.item()
    return d
