"""Sensor error models: a triad (accelerometer, gyroscope, magnetometer) and a scalar sensor.

Every error of the course is one field (or a pair) of :class:`TriadModel`, off (``None``)
by default, so a lesson can switch on one error at a time: ``model.only("offset")``.
Units are the library's SI units of the quantity measured (m/s², rad/s, µT); the
frame is the sensor's case (body) frame. :meth:`TriadModel.measure` applies, in order:

1. soft iron ``x ← S_i·x`` and hard iron ``x ← x + h`` (magnetometer surroundings);
2. alignment to the case: ``x ← Rᵀ·x`` with ``R = exp([alignment]×)`` (sensor axes are
   the case axes rotated by the small rotation vector ``alignment``, rad);
3. cross-axis sensitivity / non-orthogonality: ``x ← (I + C)·x`` (C off-diagonal);
4. non-linearity per axis: ``x ← x + k₂·x² + k₃·x³``;
5. sensitivity: ``x ← (1 + s + Σⱼ sⱼ·ΔTʲ)·x`` with ΔT = T − ``temp_ref``;
6. gyro g-sensitivity ``+ G·f`` and vibration rectification ``+ V·⟨(f − f̄)²⟩``, where f is
   the true specific force (m/s², case frame) and ⟨·⟩ its variance over the trailing
   ``vibration_window`` s (updated every window/20);
7. zero offset ``+ Z + Σⱼ zⱼ·ΔTʲ + z_V·(V − supply_ref)``;
8. noise: white (``noise_density`` ND: σ per sample = ND·√f_s), flicker / bias instability
   B (two-sided PSD B²/(2π f) as in IEEE Std 952, Allan floor ≈ 0.664·B), bias random walk K (σ_Allan = K·√(τ/3));
9. saturation at ± ``full_scale``, quantization to ``lsb``; output data rate: with
   ``odr_hz`` below the sampling rate each new value is held until the next update.

Noise convention: ``noise_density`` is the white-noise coefficient N of the Allan
deviation, σ_A(τ) = N/√τ (unit/√Hz, e.g. °/s/√Hz); a sample drawn at rate f_s has
σ = N·√f_s (the noise integrated over a bandwidth equal to f_s — the two-sided Nyquist band).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from imukit.errors import ImukitError
from imukit.rotations import from_rotvec, to_matrix

# Error group -> the fields it owns. A group is "on" when any of its fields is not None.
TRIAD_ERRORS: dict[str, tuple[str, ...]] = {
    "offset": ("offset",),
    "scale": ("scale_error",),
    "nonlinearity": ("nonlin_quadratic", "nonlin_cubic"),
    "cross_axis": ("cross_axis",),
    "alignment": ("alignment",),
    "g_sensitivity": ("g_sensitivity",),
    "vibration": ("vibration_rectification",),
    "temperature": ("offset_tc", "scale_tc"),
    "supply": ("offset_supply",),
    "noise": ("noise_density",),
    "flicker": ("bias_instability",),
    "random_walk": ("bias_random_walk",),
    "saturation": ("full_scale",),
    "quantization": ("lsb",),
    "odr": ("odr_hz",),
    "hard_iron": ("hard_iron",),
    "soft_iron": ("soft_iron",),
}

SCALAR_ERRORS: dict[str, tuple[str, ...]] = {
    "offset": ("offset",),
    "scale": ("scale_error",),
    "temperature": ("offset_tc",),
    "noise": ("noise_density", "noise_rms"),
    "random_walk": ("bias_random_walk",),
    "saturation": ("range_lo", "range_hi"),
    "quantization": ("lsb",),
    "odr": ("odr_hz",),
}

_VECTOR3 = (
    "offset",
    "scale_error",
    "nonlin_quadratic",
    "nonlin_cubic",
    "alignment",
    "offset_supply",
    "noise_density",
    "bias_instability",
    "bias_random_walk",
    "full_scale",
    "lsb",
    "hard_iron",
)
_MATRIX3 = ("cross_axis", "g_sensitivity", "vibration_rectification", "soft_iron")
_POLY3 = ("offset_tc", "scale_tc")


def _rng(rng) -> np.random.Generator:
    return rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)


def _groups_check(table: dict, names: tuple[str, ...]) -> None:
    bad = [n for n in names if n not in table]
    if bad:
        raise ImukitError(
            f"unknown error term(s) {', '.join(bad)}; known: {', '.join(table)}",
            ru=f"неизвестные составляющие погрешности: {', '.join(bad)}; известные: {', '.join(table)}",
        )


def _delta_t(temp, ref: float, n: int) -> np.ndarray:
    if temp is None:
        return np.zeros(n)
    return np.broadcast_to(np.asarray(temp, dtype=float), (n,)) - ref


def _poly(coeffs: np.ndarray, dT: np.ndarray) -> np.ndarray:
    """Σⱼ cⱼ·ΔT^(j+1) for coefficient rows cⱼ (k, m) -> (N, m)."""
    out = np.zeros((len(dT), coeffs.shape[1]))
    p = np.ones_like(dT)
    for row in coeffs:
        p = p * dT
        out += p[:, None] * row
    return out


def apply3(x: np.ndarray, M: np.ndarray) -> np.ndarray:
    """Rows of x (N, 3) times Mᵀ: each row becomes M·row.

    Written as three broadcast products: numpy's matmul of a tall (N, 3) by a 3×3 is
    many times slower than this on some BLAS builds.
    """
    out = x[:, :1] * M[:, 0]
    out += x[:, 1:2] * M[:, 1]
    out += x[:, 2:3] * M[:, 2]
    return out


BLOCK = 1 << 15
"""Samples per block in TriadModel.measure."""


def moving_mean(x: np.ndarray, window: int, axis: int = 0) -> np.ndarray:
    """Causal moving mean over ``window`` samples (fewer at the start), along ``axis``."""
    x = np.moveaxis(np.asarray(x, dtype=float), axis, -1)
    window = max(int(window), 1)
    c = np.cumsum(x, axis=-1)
    if window < c.shape[-1]:
        c[..., window:] = c[..., window:] - c[..., :-window]
    head = min(window, c.shape[-1])
    c[..., :head] /= np.arange(1, head + 1, dtype=float)
    c[..., head:] /= window
    return np.moveaxis(c, -1, axis)


def vibration_power(f: np.ndarray, dt: float, window: float) -> tuple[np.ndarray, int]:
    """Mean-square vibration per axis: the variance of f (N, 3) over the trailing ``window`` s.

    Computed from sums over steps of window/20 and updated once per step (the rectified
    bias varies slowly); returns (values (3, steps), samples per step); sample k uses
    column k // step. At the start the window is shorter (what has been seen so far).
    """
    n = len(f)
    w = max(int(round(window / dt)), 1)
    step = max(w // 20, 1)
    nb = -(-n // step)
    # sums of f and f² per step, a chunk of whole steps at a time (the record padded with
    # its last value to whole steps)
    s1, s2 = np.empty((3, nb)), np.empty((3, nb))
    chunk = max(BLOCK // step, 1)
    for b0 in range(0, nb, chunk):
        b1 = min(b0 + chunk, nb)
        a, e = b0 * step, b1 * step
        fa = np.empty((3, e - a))
        fa[:, : min(e, n) - a] = f[a : min(e, n)].T
        fa[:, min(e, n) - a :] = f[-1][:, None]
        s1[:, b0:b1] = fa.reshape(3, b1 - b0, step).sum(axis=2)
        fa *= fa
        s2[:, b0:b1] = fa.reshape(3, b1 - b0, step).sum(axis=2)
    s1 = np.cumsum(s1, axis=1)
    s2 = np.cumsum(s2, axis=1)
    wb = max(w // step, 1)
    c1, c2 = s1.copy(), s2.copy()
    c1[:, wb:] -= s1[:, :-wb]
    c2[:, wb:] -= s2[:, :-wb]
    count = np.minimum(np.arange(1, nb + 1), wb) * step
    mean = c1 / count
    var = np.maximum(c2 / count - mean * mean, 0.0)
    # column j holds the window ending at step j; samples of step j+1 use it
    return np.concatenate([np.zeros((3, 1)), var[:, :-1]], axis=1), step


def _fast_len(n: int) -> int:
    """The smallest 2^a·3^b·5^c >= n (FFT lengths numpy transforms quickly)."""
    best = 1 << max(int(np.ceil(np.log2(max(n, 1)))), 0)
    p5 = 1
    while p5 < best:
        p35 = p5
        while p35 < best:
            q = p35
            while q < n:
                q *= 2
            best = min(best, q)
            p35 *= 3
        p5 *= 5
    return best


def flicker_noise(n: int, dt: float, b: np.ndarray, rng=None) -> np.ndarray:
    """Flicker (1/f) noise (n, m): two-sided PSD b²/(2π f), one-sided b²/(π f) (IEEE Std 952).

    Synthesised in the frequency domain down to f = 1/(n·dt); its Allan deviation
    has the flat floor √(2 ln 2/π)·b ≈ 0.664·b.
    """
    rng = _rng(rng)
    b = np.atleast_1d(np.asarray(b, dtype=float))
    m = len(b)
    L = _fast_len(n)
    fs = 1.0 / dt
    f = np.arange(L // 2 + 1) * (fs / L)
    amp = np.zeros_like(f)
    amp[1:] = np.sqrt(L * fs / (4.0 * np.pi * f[1:]))
    spec = np.empty((m, len(f)), dtype=complex)
    spec.real = rng.standard_normal((m, len(f)))
    spec.imag = rng.standard_normal((m, len(f)))
    spec *= amp
    x = np.fft.irfft(spec, n=L, axis=-1)[:, :n].T
    return x * b


SLOW_RATE_HZ = 200.0
"""Flicker and random walk are drawn at most at this rate and linearly interpolated above it."""


def _slow_step(dt: float) -> int:
    """Samples per slow-bias value: the bias is drawn at most at SLOW_RATE_HZ."""
    return max(int(np.ceil((1.0 / dt) / SLOW_RATE_HZ - 1e-9)), 1)


def slow_bias(
    n: int,
    dt: float,
    instability=None,
    random_walk=None,
    rng=None,
    layout: str = "rows",
    coarse: bool = False,
):
    """Flicker (bias instability B) plus bias random walk K, (n, 3), sampled every ``dt`` s.

    Above ``SLOW_RATE_HZ`` both are synthesised at a rate of 1/(d·dt) ≤ SLOW_RATE_HZ
    and interpolated linearly (their power above 100 Hz is what the interpolation
    drops; it is negligible beside any white noise). Draws: flicker, then random walk.
    ``layout`` "rows" gives (n, 3), "axes" (3, n); ``coarse`` returns (values (3, m), d)
    before the interpolation, for the caller to interpolate block by block.
    """
    rng = _rng(rng)
    d = _slow_step(dt)
    m = (n - 1) // d + 2 if d > 1 else n
    ds = dt * d
    out = np.zeros((m, 3))
    if instability is not None:
        out += flicker_noise(m, ds, np.broadcast_to(instability, (3,)), rng)
    if random_walk is not None:
        out += np.cumsum(
            rng.standard_normal((m, 3)) * (np.broadcast_to(random_walk, (3,)) * np.sqrt(ds)), axis=0
        )
    if coarse:
        return np.ascontiguousarray(out.T), d
    if d > 1:
        fine = np.arange(n, dtype=float)
        coarse = np.arange(m, dtype=float) * d
        out = np.stack([np.interp(fine, coarse, out[:, k]) for k in range(3)])
    else:
        out = np.ascontiguousarray(out.T)
    return out if layout == "axes" else out.T


def _part(v, rows):
    return v if v is None or np.ndim(v) == 0 else v[rows]


def _updates(n: int, dt: float, odr: float) -> tuple[np.ndarray, np.ndarray]:
    """(indices of the samples at which an output update (t = m/odr) lands, hold counts).

    Update m is first seen by sample ceil(m/(odr·dt)); it is held until the next one.
    """
    m_last = int(np.floor((n - 1) * dt * odr + 1e-9))
    j = np.arange(m_last + 2, dtype=float)
    j /= odr * dt
    j -= 1e-9
    np.ceil(j, out=j)
    j = j.astype(np.int64)
    np.minimum(j, n, out=j)
    keep = np.empty(len(j), dtype=bool)
    keep[0] = True
    np.greater(j[1:], j[:-1], out=keep[1:])  # j is sorted: drop the repeats
    keep &= j < n
    starts = j[keep]
    counts = np.empty_like(starts)
    np.subtract(starts[1:], starts[:-1], out=counts[:-1])
    counts[-1] = n - starts[-1]
    return starts, counts


def _noise_block(dec: int, held: bool) -> int:
    """Output values per block of white noise: BLOCK, or a multiple of the slow-bias step ``dec``
    so that unheld blocks start on its samples. The white noise is drawn block by block, so this
    fixes the random stream (``measure`` and ``measure_reference`` draw the same numbers)."""
    return BLOCK if dec <= 1 or held else max(BLOCK // dec, 1) * dec


def _white(rng: np.random.Generator, m: int, block: int) -> np.ndarray:
    """(3, m) standard normal values drawn in blocks of ``block`` columns, as ``measure`` draws them."""
    return np.concatenate(
        [rng.standard_normal((3, min(block, m - a))) for a in range(0, m, block)]
        or [np.empty((3, 0))],
        axis=1,
    )


def _compact(v):
    """A scalar when an array holds one value throughout (the cheap path), else the array."""
    if v is None or np.ndim(v) == 0:
        return v
    a = np.asarray(v, dtype=float)
    if a.size and a.min() == a.max():
        return float(a.flat[0])
    return a


def hold(x: np.ndarray, dt: float, odr: float, axis: int = -1) -> np.ndarray:
    """Sample-and-hold at ``odr`` Hz: each output update (t = m/odr) is held until the next.

    Sample k (t = k·dt) shows the latest update at or before it, i.e. the sample with
    index ceil(m/(odr·dt)) for m = floor(k·dt·odr).
    """
    starts, counts = _updates(x.shape[axis], dt, odr)
    return np.repeat(np.take(x, starts, axis=axis), counts, axis=axis)


@dataclass
class TriadModel:
    """A three-axis sensor's errors, each one field (None = off). See the module docstring.

    Units: the quantity's SI unit ``unit`` ("m/s^2", "rad/s", "uT"); fractions for
    ``scale_error``/``cross_axis``; ``nonlin_quadratic`` 1/unit, ``nonlin_cubic`` 1/unit²;
    ``alignment`` rad (rotation vector); ``g_sensitivity`` unit per m/s² (3×3);
    ``vibration_rectification`` unit per (m/s²)² (3×3, or 3 for a diagonal);
    ``offset_tc`` rows unit/°C^j and ``scale_tc`` rows 1/°C^j (j = 1, 2, ...; a single
    row is linear); ``offset_supply`` unit/V; ``noise_density`` unit/√Hz;
    ``bias_instability`` unit; ``bias_random_walk`` unit/√s; ``full_scale``, ``lsb``,
    ``hard_iron`` unit; ``soft_iron`` 3×3 (identity = none); ``odr_hz`` Hz.
    """

    kind: str = "acc"
    name: str = "triad"
    unit: str = "m/s^2"
    offset: np.ndarray | None = None
    scale_error: np.ndarray | None = None
    nonlin_quadratic: np.ndarray | None = None
    nonlin_cubic: np.ndarray | None = None
    cross_axis: np.ndarray | None = None
    alignment: np.ndarray | None = None
    g_sensitivity: np.ndarray | None = None
    vibration_rectification: np.ndarray | None = None
    offset_tc: np.ndarray | None = None
    scale_tc: np.ndarray | None = None
    offset_supply: np.ndarray | None = None
    noise_density: np.ndarray | None = None
    bias_instability: np.ndarray | None = None
    bias_random_walk: np.ndarray | None = None
    full_scale: np.ndarray | None = None
    lsb: np.ndarray | None = None
    odr_hz: float | None = None
    hard_iron: np.ndarray | None = None
    soft_iron: np.ndarray | None = None
    temp_ref: float = 25.0
    supply_ref: float = 3.0
    vibration_window: float = 1.0

    def __post_init__(self) -> None:
        for name in _VECTOR3:
            v = getattr(self, name)
            if v is not None:
                setattr(self, name, np.broadcast_to(np.asarray(v, dtype=float), (3,)).copy())
        for name in _MATRIX3:
            v = getattr(self, name)
            if v is not None:
                v = np.asarray(v, dtype=float)
                if v.ndim <= 1:
                    v = np.diag(np.broadcast_to(v, (3,)))
                if v.shape != (3, 3):
                    raise ImukitError(
                        f"{name} must be a 3×3 matrix (or 3 diagonal values), got shape {v.shape}",
                        ru=f"{name} должен быть матрицей 3×3 (или 3 диагональными значениями), получена форма {v.shape}",
                    )
                if name == "cross_axis":
                    v = v - np.diag(np.diag(v))
                setattr(self, name, v.copy())
        for name in _POLY3:
            v = getattr(self, name)
            if v is not None:
                v = np.asarray(v, dtype=float)
                v = np.broadcast_to(v, (1, 3)) if v.ndim <= 1 else v
                if v.shape[1] != 3:
                    raise ImukitError(
                        f"{name} must have rows of 3 coefficients, got shape {v.shape}",
                        ru=f"{name} должен состоять из строк по 3 коэффициента, получена форма {v.shape}",
                    )
                setattr(self, name, np.array(v))
        if self.odr_hz is not None:
            self.odr_hz = float(self.odr_hz)

    # --- switching errors on and off ---------------------------------------------------------
    @property
    def errors_on(self) -> list[str]:
        """Names of the error groups that are switched on."""
        return [
            g
            for g, fields in TRIAD_ERRORS.items()
            if any(getattr(self, f) is not None for f in fields)
        ]

    def only(self, *groups: str) -> TriadModel:
        """A copy with only these error groups kept (e.g. ``only("offset", "noise")``)."""
        _groups_check(TRIAD_ERRORS, groups)
        off = [f for g, fields in TRIAD_ERRORS.items() if g not in groups for f in fields]
        return dataclasses.replace(self, **{f: None for f in off})

    def without(self, *groups: str) -> TriadModel:
        """A copy with these error groups switched off."""
        _groups_check(TRIAD_ERRORS, groups)
        return dataclasses.replace(self, **{f: None for g in groups for f in TRIAD_ERRORS[g]})

    def ideal(self) -> TriadModel:
        """A copy with every error off."""
        return self.only()

    # --- the model -------------------------------------------------------------------------------
    def sensitivity(self, temp=None, n: int = 1) -> np.ndarray:
        """The scale factor 1 + s + Σ sⱼΔTʲ per axis, shape (n, 3)."""
        s = np.ones((n, 3))
        if self.scale_error is not None:
            s = s + self.scale_error
        if self.scale_tc is not None:
            s = s + _poly(self.scale_tc, _delta_t(temp, self.temp_ref, n))
        return s

    def bias(self, temp=None, supply_v=None, n: int = 1) -> np.ndarray:
        """The deterministic zero offset Z + Σ zⱼΔTʲ + z_V·ΔV per axis, shape (n, 3)."""
        z = np.zeros((n, 3))
        if self.offset is not None:
            z = z + self.offset
        if self.offset_tc is not None:
            z = z + _poly(self.offset_tc, _delta_t(temp, self.temp_ref, n))
        if self.offset_supply is not None and supply_v is not None:
            dv = np.broadcast_to(np.asarray(supply_v, dtype=float), (n,)) - self.supply_ref
            z = z + dv[:, None] * self.offset_supply
        return z

    def linear_part(self) -> tuple[np.ndarray, np.ndarray]:
        """(M, b) of the linear input stage: x ← M·x + b (soft iron, hard iron, alignment, cross-axis)."""
        M = np.eye(3)
        b = np.zeros(3)
        if self.soft_iron is not None:
            M = self.soft_iron @ M
        if self.hard_iron is not None:
            b = b + self.hard_iron
        if self.alignment is not None:
            R = to_matrix(from_rotvec(self.alignment))
            M, b = R.T @ M, R.T @ b
        if self.cross_axis is not None:
            K = np.eye(3) + self.cross_axis
            M, b = K @ M, K @ b
        return M, b

    def measure_reference(
        self, true, dt: float, rng=None, temp=None, supply_v=None, accel=None
    ) -> np.ndarray:
        """What the sensor outputs, written as the model: whole arrays, in lesson 5's order.

        The same arguments, random draws and result as :meth:`measure` (the fast engine the
        simulator uses); slower and simpler, it is the definition the tests hold measure to.
        """
        true = self._checked(true)
        n = len(true)
        rng = _rng(rng)
        f = self._force(true, accel)
        slow = None
        if self.bias_instability is not None or self.bias_random_walk is not None:
            slow = slow_bias(n, dt, self.bias_instability, self.bias_random_walk, rng)
        M, b = self.linear_part()
        x = true @ M.T + b  # 1–3: soft and hard iron, alignment, cross-axis
        if self.nonlin_quadratic is not None or self.nonlin_cubic is not None:  # 4
            k2 = 0.0 if self.nonlin_quadratic is None else self.nonlin_quadratic
            k3 = 0.0 if self.nonlin_cubic is None else self.nonlin_cubic
            x = x + k2 * x**2 + k3 * x**3
        x = x * self.sensitivity(temp, n)  # 5
        if self.g_sensitivity is not None:  # 6
            x = x + f @ self.g_sensitivity.T
        if self.vibration_rectification is not None:
            power, step = vibration_power(f, dt, self.vibration_window)
            x = x + (self.vibration_rectification @ power[:, np.arange(n) // step]).T
        x = x + self.bias(temp, supply_v, n)  # 7
        held = self.odr_hz is not None and self.odr_hz < 1.0 / dt
        rows, counts = _updates(n, dt, self.odr_hz) if held else (np.arange(n), None)
        if self.noise_density is not None:  # 8: white noise on the samples the chip updates
            rate = 1.0 / dt if self.odr_hz is None else min(1.0 / dt, self.odr_hz)
            dec = _slow_step(dt) if slow is not None else 1
            x[rows] += (
                _white(rng, len(rows), _noise_block(dec, held))
                * (self.noise_density * np.sqrt(rate))[:, None]
            ).T
        if slow is not None:
            x = x + slow
        if self.lsb is not None:  # 9: quantisation, range, output data rate
            x = np.rint(x / self.lsb) * self.lsb
        if self.full_scale is not None:
            hi = (
                self.full_scale
                if self.lsb is None
                else np.floor(self.full_scale / self.lsb + 1e-9) * self.lsb
            )
            x = np.clip(x, -hi, hi)
        return x[np.repeat(rows, counts)] if held else x

    def _checked(self, true) -> np.ndarray:
        true = np.asarray(true, dtype=float)
        if true.ndim != 2 or true.shape[1] != 3:
            raise ImukitError(
                f"the true input must have shape (N, 3), got {true.shape}",
                ru=f"истинный входной сигнал должен иметь форму (N, 3), получено {true.shape}",
            )
        return true

    def measure(
        self, true, dt: float, rng=None, temp=None, supply_v=None, accel=None
    ) -> np.ndarray:
        """What the sensor outputs for the true input ``true`` (N, 3), sampled every ``dt`` s.

        ``temp`` (°C, scalar or (N,)) drives the temperature terms; ``supply_v`` (V) the
        supply term; ``accel`` (N, 3) m/s² the true specific force for g-sensitivity and
        vibration rectification (an accelerometer uses ``true`` when it is omitted).
        Random draws, for the terms that are on: flicker and random walk (whole record),
        then white noise block by block (blocks of ``BLOCK`` samples).
        """
        true = self._checked(true)
        n = len(true)
        rng = _rng(rng)
        temp = _compact(temp)
        supply_v = _compact(supply_v)
        f = self._force(true, accel)
        vib = None
        if self.vibration_rectification is not None:
            vib, vib_step = vibration_power(f, dt, self.vibration_window)
        slow = None
        if self.bias_instability is not None or self.bias_random_walk is not None:
            slow, dec = slow_bias(
                n, dt, self.bias_instability, self.bias_random_walk, rng, coarse=True
            )
        linear = any(
            getattr(self, k) is not None
            for k in ("soft_iron", "hard_iron", "alignment", "cross_axis")
        )
        M, b = self.linear_part()
        k2 = None if self.nonlin_quadratic is None else self.nonlin_quadratic[:, None]
        k3 = None if self.nonlin_cubic is None else self.nonlin_cubic[:, None]
        scaled = self.scale_error is not None or self.scale_tc is not None
        biased = (
            self.offset is not None
            or self.offset_tc is not None
            or (self.offset_supply is not None and supply_v is not None)
        )
        varying = np.ndim(temp) > 0 or np.ndim(supply_v) > 0
        const_s = self.sensitivity(temp, 1).T if scaled and np.ndim(temp) == 0 else None
        const_z = self.bias(temp, supply_v, 1).T if biased and not varying else None
        rate = 1.0 / dt if self.odr_hz is None else min(1.0 / dt, self.odr_hz)
        sigma = (
            None if self.noise_density is None else (self.noise_density * np.sqrt(rate))[:, None]
        )
        lsb = None if self.lsb is None else self.lsb[:, None]
        hi = None
        if self.full_scale is not None:
            hi = (
                self.full_scale
                if self.lsb is None
                else np.floor(self.full_scale / self.lsb + 1e-9) * self.lsb
            )
            hi = hi[:, None]
        held = self.odr_hz is not None and self.odr_hz < 1.0 / dt
        # With an output data rate below the sampling rate each update sample's value is
        # held until the next update (sample-and-hold); only the update samples draw noise.
        rows, counts = _updates(n, dt, self.odr_hz) if held else (None, None)
        m = n if rows is None else len(rows)
        # The output is built in place, block by block, in a (3, n) array whose rows are
        # contiguous: the temporaries stay in cache and are reused, several times faster
        # than whole-record passes on long records. Returned as its (n, 3) transpose.
        # A block is BLOCK output values (update samples when held: the noise is drawn
        # block by block, so this fixes the random stream). Unless the updates are sparse
        # (a data rate below half the sampling rate: compute the updates alone, then hold
        # them), the deterministic terms are computed at every sample the block covers.
        out = np.empty((3, n))
        dense = rows is None or self.odr_hz * dt > 0.5
        block = _noise_block(dec if slow is not None else 1, rows is not None)
        if rows is None:
            spans = [(a, min(a + block, n)) for a in range(0, n, block)]
        elif dense:
            edges = [*rows[::block].tolist(), n]
            spans = list(zip(edges[:-1], edges[1:], strict=True))
        else:
            spans = [(a, min(a + block, m)) for a in range(0, m, block)]
        width = max(e - a for a, e in spans)
        scratch = [np.empty(3 * width) for _ in range(3)]
        if slow is not None and dec > 1:
            slope = slow[:, 1:] - slow[:, :-1]
            frac = np.tile(np.arange(dec) / dec, -(-width // dec) + 1)
        for k, (a, e) in enumerate(spans):
            L = e - a
            buf, tmp, tmp2 = (v[: 3 * L].reshape(3, L) for v in scratch)
            u0, u1 = k * block, min(k * block + block, m)  # the output values of the block
            if dense:
                r = slice(a, e)
                x = out[:, a:e]
            else:
                r = rows[a:e]
                x = buf
            if linear:
                tmp[...] = true[r].T
                np.matmul(M, tmp, out=x)
                x += b[:, None]
            else:
                x[...] = true[r].T
            if k2 is not None or k3 is not None:
                if k3 is None:
                    poly = k2
                else:
                    poly = np.multiply(k3, x, out=tmp)
                    if k2 is not None:
                        poly += k2
                np.multiply(x, x, out=tmp2)
                tmp2 *= poly
                x += tmp2
            if scaled:
                x *= const_s if const_s is not None else self.sensitivity(temp[r], L).T
            if self.g_sensitivity is not None:
                x += np.matmul(self.g_sensitivity, f[r].T, out=tmp)
            if vib is not None:
                if dense:
                    c0 = a // vib_step
                    power = np.repeat(vib[:, c0 : (e - 1) // vib_step + 1], vib_step, axis=1)
                    power = power[:, a - c0 * vib_step :][:, :L]
                else:
                    power = vib[:, r // vib_step]
                x += np.matmul(self.vibration_rectification, power, out=tmp)
            if biased:
                if const_z is not None:
                    x += const_z
                else:
                    x += self.bias(_part(temp, r), _part(supply_v, r), L).T
            if sigma is not None:
                nu = u1 - u0
                noise = rng.standard_normal(out=scratch[2][: 3 * nu].reshape(3, nu))
                noise *= sigma
                if dense and rows is not None:
                    x[:, rows[u0:u1] - a] += noise
                else:
                    x += noise
            if slow is not None:
                if dec == 1:
                    x += slow[:, r]
                elif not dense:
                    j = r // dec
                    x += slow[:, j]
                    x += slope[:, j] * ((r - j * dec) / dec)
                else:
                    # each coarse value and its slope to the next serve dec consecutive samples
                    c0, c = a // dec, -(-(e - a + a % dec) // dec)
                    off = a - c0 * dec
                    if off == 0 and c * dec == L:
                        x3 = x.view()
                        x3.shape = (3, c, dec)  # a view of ``out``, never a copy
                        x3 += slow[:, c0 : c0 + c, None]
                        t3 = tmp.view()
                        t3.shape = (3, c, dec)
                        np.multiply(slope[:, c0 : c0 + c, None], frac[:dec], out=t3)
                        x3 += t3
                    else:
                        x += np.repeat(slow[:, c0 : c0 + c], dec, axis=1)[:, off : off + L]
                        rep = np.repeat(slope[:, c0 : c0 + c], dec, axis=1)[:, off : off + L]
                        x += np.multiply(rep, frac[off : off + L], out=tmp)
            if lsb is not None:
                x /= lsb
                np.rint(x, out=x)
                x *= lsb
            if hi is not None:
                np.clip(x, -hi, hi, out=x)
            if rows is not None:
                # hold: every sample shows the latest update at or before it
                if dense:
                    x[...] = x[:, np.repeat(rows[u0:u1] - a, counts[u0:u1])]
                else:
                    end = rows[e] if e < m else n
                    out[:, rows[a] : end] = np.repeat(x, counts[a:e], axis=1)
        return out.T

    def _force(self, true, accel) -> np.ndarray | None:
        """The true specific force for g-sensitivity and vibration (None when both are off)."""
        if self.g_sensitivity is None and self.vibration_rectification is None:
            return None
        if accel is not None:
            f = np.asarray(accel, dtype=float)
        elif self.kind == "acc":
            f = np.asarray(true, dtype=float)
        else:
            raise ImukitError(
                f"{self.name}: g-sensitivity and vibration need the true specific force; pass accel=",
                ru=f"{self.name}: для g-чувствительности и вибрации нужно истинное кажущееся ускорение; передайте accel=",
            )
        if f.shape != np.shape(true):
            raise ImukitError(
                f"accel has shape {f.shape}, the true input {np.shape(true)}",
                ru=f"accel имеет форму {f.shape}, а истинный входной сигнал — {np.shape(true)}",
            )
        return f

    # --- metadata --------------------------------------------------------------------------------
    def to_dict(self) -> dict:
        """JSON-able parameters (arrays as lists), the errors that are on only."""
        out = {"kind": self.kind, "name": self.name, "unit": self.unit, "temp_ref": self.temp_ref}
        for g in self.errors_on:
            for f in TRIAD_ERRORS[g]:
                v = getattr(self, f)
                if v is not None:
                    out[f] = v.tolist() if isinstance(v, np.ndarray) else v
        if "supply" in self.errors_on:
            out["supply_ref"] = self.supply_ref
        if "vibration" in self.errors_on:
            out["vibration_window"] = self.vibration_window
        return out

    @classmethod
    def from_dict(cls, d: dict) -> TriadModel:
        """The inverse of :meth:`to_dict`."""
        names = {f.name for f in dataclasses.fields(cls)}
        return cls(**{k: v for k, v in d.items() if k in names})


@dataclass
class ScalarModel:
    """A one-channel sensor (pressure in Pa, temperature in °C) and its errors (None = off).

    out = (1 + s)·x + Z + Σ zⱼ·ΔTʲ + white noise (σ = ND·√f_s, plus ``noise_rms`` σ per
    sample regardless of rate) + random walk, clipped to [range_lo, range_hi], quantized
    to ``lsb``, held at ``odr_hz``.
    """

    kind: str = "pressure"
    name: str = "scalar"
    unit: str = "Pa"
    offset: float | None = None
    scale_error: float | None = None
    offset_tc: np.ndarray | None = None
    noise_density: float | None = None
    noise_rms: float | None = None
    bias_random_walk: float | None = None
    range_lo: float | None = None
    range_hi: float | None = None
    lsb: float | None = None
    odr_hz: float | None = None
    temp_ref: float = 25.0

    def __post_init__(self) -> None:
        if self.offset_tc is not None:
            self.offset_tc = np.atleast_1d(np.asarray(self.offset_tc, dtype=float))

    @property
    def errors_on(self) -> list[str]:
        return [
            g
            for g, fields in SCALAR_ERRORS.items()
            if any(getattr(self, f) is not None for f in fields)
        ]

    def only(self, *groups: str) -> ScalarModel:
        _groups_check(SCALAR_ERRORS, groups)
        off = [f for g, fields in SCALAR_ERRORS.items() if g not in groups for f in fields]
        return dataclasses.replace(self, **{f: None for f in off})

    def without(self, *groups: str) -> ScalarModel:
        _groups_check(SCALAR_ERRORS, groups)
        return dataclasses.replace(self, **{f: None for g in groups for f in SCALAR_ERRORS[g]})

    def ideal(self) -> ScalarModel:
        return self.only()

    def measure(self, true, dt: float, rng=None, temp=None) -> np.ndarray:
        """The output (N,) for the true values ``true`` (N,) sampled every ``dt`` s.

        Random draws, for the terms that are on: white noise (whole record), then the
        random walk (whole record); computed block by block (same values, less memory).
        """
        true = np.asarray(true, dtype=float)
        if true.ndim != 1:
            raise ImukitError(
                f"the true input must have shape (N,), got {true.shape}",
                ru=f"истинный входной сигнал должен иметь форму (N,), получено {true.shape}",
            )
        n = len(true)
        rng = _rng(rng)
        rate = 1.0 / dt if self.odr_hz is None else min(1.0 / dt, self.odr_hz)
        sigma2 = 0.0
        if self.noise_density is not None:
            sigma2 += self.noise_density**2 * rate
        if self.noise_rms is not None:
            sigma2 += self.noise_rms**2
        sigma = np.sqrt(sigma2) if sigma2 > 0 else None
        walk = None if self.bias_random_walk is None else self.bias_random_walk * np.sqrt(dt)
        temp = None if temp is None else np.asarray(temp, dtype=float)
        x = np.empty(n)
        buf = np.empty(min(BLOCK, n))
        spans = [(a, min(a + BLOCK, n)) for a in range(0, n, BLOCK)]
        for a, e in spans:
            xb = x[a:e]
            xb[...] = true[a:e]
            if self.scale_error is not None:
                xb *= 1.0 + self.scale_error
            if self.offset is not None:
                xb += self.offset
            if self.offset_tc is not None:
                tb = None if temp is None else (temp if temp.ndim == 0 else temp[a:e])
                xb += _poly(self.offset_tc[:, None], _delta_t(tb, self.temp_ref, e - a))[:, 0]
            if sigma is not None:
                noise = rng.standard_normal(out=buf[: e - a])
                noise *= sigma
                xb += noise
        carry = 0.0
        for a, e in spans:
            xb = x[a:e]
            if walk is not None:
                # the running sum continues across blocks exactly as one cumulative sum
                steps = rng.standard_normal(out=buf[: e - a])
                steps *= walk
                if a > 0:
                    steps[0] += carry
                np.cumsum(steps, out=steps)
                carry = steps[-1]
                xb += steps
            if self.lsb is not None:
                xb /= self.lsb
                np.rint(xb, out=xb)
                xb *= self.lsb
            if self.range_lo is not None or self.range_hi is not None:
                np.clip(xb, self.range_lo, self.range_hi, out=xb)
        if self.odr_hz is not None and self.odr_hz < 1.0 / dt:
            x = hold(x, dt, self.odr_hz)
        return x

    def to_dict(self) -> dict:
        out = {"kind": self.kind, "name": self.name, "unit": self.unit, "temp_ref": self.temp_ref}
        for g in self.errors_on:
            for f in SCALAR_ERRORS[g]:
                v = getattr(self, f)
                if v is not None:
                    out[f] = v.tolist() if isinstance(v, np.ndarray) else v
        return out

    @classmethod
    def from_dict(cls, d: dict) -> ScalarModel:
        names = {f.name for f in dataclasses.fields(cls)}
        return cls(**{k: v for k, v in d.items() if k in names})


@dataclass
class IMUModel:
    """A board: up to three triads and two scalar sensors (any may be None).

    ``supply_v`` is the board's supply voltage (V) fed to the supply-voltage terms.
    """

    acc: TriadModel | None = None
    gyr: TriadModel | None = None
    mag: TriadModel | None = None
    baro: ScalarModel | None = None
    thermo: ScalarModel | None = None
    name: str = "custom"
    supply_v: float = 3.0

    @property
    def channels(self) -> list[str]:
        """Recording channel names this board produces."""
        pairs = (
            ("acc", self.acc),
            ("gyr", self.gyr),
            ("mag", self.mag),
            ("pressure", self.baro),
            ("temp", self.thermo),
        )
        return [c for c, m in pairs if m is not None]

    def sensors(self) -> dict:
        """{"acc": model, ...} for the sensors present."""
        return {
            k: v
            for k, v in (
                ("acc", self.acc),
                ("gyr", self.gyr),
                ("mag", self.mag),
                ("baro", self.baro),
                ("thermo", self.thermo),
            )
            if v is not None
        }

    def only(self, *groups: str) -> IMUModel:
        """Keep only these error groups in every sensor (names a sensor lacks are ignored)."""
        kw = {}
        for key, m in self.sensors().items():
            table = TRIAD_ERRORS if isinstance(m, TriadModel) else SCALAR_ERRORS
            kw[key] = m.only(*[g for g in groups if g in table])
        _groups_check({**TRIAD_ERRORS, **SCALAR_ERRORS}, groups)
        return dataclasses.replace(self, **kw)

    def without(self, *groups: str) -> IMUModel:
        """Switch these error groups off in every sensor."""
        _groups_check({**TRIAD_ERRORS, **SCALAR_ERRORS}, groups)
        kw = {}
        for key, m in self.sensors().items():
            table = TRIAD_ERRORS if isinstance(m, TriadModel) else SCALAR_ERRORS
            kw[key] = m.without(*[g for g in groups if g in table])
        return dataclasses.replace(self, **kw)

    def ideal(self) -> IMUModel:
        """The same board with every error off (outputs equal the truth)."""
        return self.only()

    def measure(
        self,
        dt: float,
        rng=None,
        *,
        specific_force=None,
        omega=None,
        field=None,
        pressure=None,
        temp=None,
        supply_v=None,
        on_sensor=None,
    ) -> dict:
        """Outputs {channel: array} from true inputs (body frame, SI; temp °C, default 25).

        Sensors draw from ``rng`` in a fixed order: acc, gyr, mag, baro, thermo.
        ``on_sensor(k)`` is called after the k-th sensor (1-based), for progress bars.
        """
        rng = _rng(rng)
        supply = self.supply_v if supply_v is None else supply_v
        given = [v for v in (specific_force, omega, field, pressure) if v is not None]
        if not given:
            raise ImukitError(
                "IMUModel.measure needs at least one true input",
                ru="IMUModel.measure нужен хотя бы один истинный входной сигнал",
            )
        n = len(given[0])
        tv = np.full(n, 25.0) if temp is None else np.broadcast_to(np.asarray(temp, float), (n,))
        jobs = (
            ("acc", self.acc, lambda m: m.measure(specific_force, dt, rng, tv, supply)),
            ("gyr", self.gyr, lambda m: m.measure(omega, dt, rng, tv, supply, specific_force)),
            ("mag", self.mag, lambda m: m.measure(field, dt, rng, tv, supply)),
            ("pressure", self.baro, lambda m: m.measure(pressure, dt, rng, temp=tv)),
            ("temp", self.thermo, lambda m: m.measure(tv, dt, rng)),
        )
        out = {}
        k = 0
        for channel, model, run in jobs:
            if model is None:
                continue
            out[channel] = run(model)
            k += 1
            if on_sensor is not None:
                on_sensor(k)
        return out

    def to_dict(self) -> dict:
        """JSON-able description of the board and the errors that are on."""
        return {
            "name": self.name,
            "supply_v": self.supply_v,
            **{k: m.to_dict() for k, m in self.sensors().items()},
        }
