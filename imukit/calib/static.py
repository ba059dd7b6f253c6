"""Finding the still parts of a recording, and grouping them by the direction of gravity.

The detector follows imu_tk (Tedaldi et al., ICRA 2014): the variance of the signal in a sliding
window is compared with a threshold that is a multiple ``k`` of the noise variance. The noise
variance comes from an initial rest interval when one is given (``init_s``, as imu_tk does), else
from the quietest windows of the recording itself (a low percentile), so the threshold adapts to
each sensor. With a gyroscope, a window also counts as moving when the mean rate differs from the
rest rate (a constant-rate turn has a small variance but is not still).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from imukit.errors import CalibrationError
from imukit.i18n import Text
from imukit.io import timebase

# Absolute floors of the noise variance per axis, so a quantised, noiseless-looking channel
# (every sample the same code) does not make every window "moving".
_FLOOR = {"acc": (1e-4) ** 2, "gyr": (1e-5) ** 2, "mag": (1e-2) ** 2}

FACES = ("+x", "-x", "+y", "-y", "+z", "-z")


@dataclasses.dataclass
class StaticSegment:
    """Samples i0 ≤ i < i1 at rest; means of each triad present (sensor units)."""

    i0: int
    i1: int
    t0: float
    t1: float
    acc: np.ndarray | None = None
    gyr: np.ndarray | None = None
    mag: np.ndarray | None = None
    acc_std: np.ndarray | None = None
    gyr_std: np.ndarray | None = None

    @property
    def n(self) -> int:
        return self.i1 - self.i0

    @property
    def duration(self) -> float:
        return self.t1 - self.t0


@dataclasses.dataclass
class Pose:
    """Static segments with the same gravity direction (within the grouping tolerance)."""

    segments: list[StaticSegment]
    acc: np.ndarray  # sample-weighted mean, sensor units
    n: int
    duration: float
    face: str | None = None  # "+x" ... when within the face tolerance of a body axis

    @property
    def direction(self) -> np.ndarray:
        return self.acc / np.linalg.norm(self.acc)


def mean_rate(t: np.ndarray) -> float:
    """Samples per second: the input layer's one policy (the mean rate inside the segments)."""
    if len(t) < 2 or t[-1] <= t[0]:
        raise CalibrationError(
            "the recording is too short to find still segments; record at least a few seconds",
            ru="запись слишком коротка, чтобы найти участки покоя; запишите хотя бы несколько секунд",
        )
    return timebase.mean_rate(t)


def moving_variance(x: np.ndarray, w: int) -> np.ndarray:
    """Per-sample variance of x (N, d) over a centred window of w samples, summed over axes."""
    x = np.asarray(x, float)
    if x.ndim == 1:
        x = x[:, None]
    n = len(x)
    w = int(max(3, min(w, n)))
    x = x - x.mean(axis=0)
    c1 = np.vstack([np.zeros((1, x.shape[1])), np.cumsum(x, axis=0)])
    c2 = np.vstack([np.zeros((1, x.shape[1])), np.cumsum(x * x, axis=0)])
    lo = np.clip(np.arange(n) - w // 2, 0, n - w)
    hi = lo + w
    s1 = c1[hi] - c1[lo]
    s2 = c2[hi] - c2[lo]
    var = (s2 - s1 * s1 / w) / (w - 1)
    return np.maximum(var, 0.0).sum(axis=1)


def _moving_mean(x: np.ndarray, w: int) -> np.ndarray:
    n = len(x)
    w = int(max(1, min(w, n)))
    c = np.vstack([np.zeros((1, x.shape[1])), np.cumsum(x, axis=0)])
    lo = np.clip(np.arange(n) - w // 2, 0, n - w)
    return (c[lo + w] - c[lo]) / w


def _noise_level(stat: np.ndarray, t: np.ndarray, init_s: float | None, floor: float) -> float:
    if init_s is not None:
        sel = t < t[0] + init_s
        level = float(np.median(stat[sel])) if sel.sum() >= 3 else float(np.percentile(stat, 10))
    else:
        level = float(np.percentile(stat, 10))
    return max(level, floor)


def static_mask(
    t: np.ndarray,
    acc: np.ndarray | None = None,
    gyr: np.ndarray | None = None,
    *,
    window_s: float = 1.0,
    k: float = 4.0,
    init_s: float | None = None,
) -> np.ndarray:
    """Boolean (N,): True where the board is still. acc (N, 3) m/s², gyr (N, 3) rad/s (either may be None)."""
    if acc is None and gyr is None:
        raise CalibrationError(
            "static detection needs an acc or gyr channel",
            ru="для поиска участков покоя нужен канал acc или gyr",
        )
    t = np.asarray(t, float)
    w = max(3, int(round(window_s * mean_rate(t))))
    mask = np.ones(len(t), bool)
    for name, x in (("acc", acc), ("gyr", gyr)):
        if x is None:
            continue
        x = np.asarray(x, float)
        if not np.all(np.isfinite(x)):
            raise CalibrationError(
                f"{name} has NaN or infinite values; remove those samples (or record again) before calibrating",
                ru=f"в {name} есть NaN или бесконечные значения; удалите эти отсчёты (или запишите заново) перед калибровкой",
            )
        var = moving_variance(x, w)
        level = _noise_level(var, t, init_s, 3 * _FLOOR[name])
        mask &= var < k * level
        if name == "gyr":
            mask &= _not_turning(x, mask, t, w, level, k)
    return mask


def _not_turning(
    x: np.ndarray, quiet: np.ndarray, t: np.ndarray, w: int, level: float, k: float
) -> np.ndarray:
    """False on quiet runs whose mean rate is far from the rest rate around them (steady turns).

    A steady turn has a small variance, so the variance test alone takes it for rest. Each quiet
    run's median rate is compared with the median of the run medians within ±60 s (the rest rate,
    which may drift slowly with temperature); a run is a turn when it differs by more than
    max(0.5 °/s, 5 σ of its mean, 4 σ of one sample): the rest rate of a real gyro moves
    with orientation (g-sensitivity) by more than the noise of a mean.
    """
    runs = segments_from_mask(quiet, t, 1)
    if not runs:
        return quiet
    med = np.array([np.median(x[a:b], axis=0) for a, b in runs])
    mid = np.array([t[(a + b - 1) // 2] for a, b in runs])
    keep = np.ones(len(x), bool)
    for (a, b), m, tm in zip(runs, med, mid, strict=False):
        near = np.abs(mid - tm) <= 60.0
        ref = np.median(med[near], axis=0)
        tol = max(np.radians(0.5), 5 * np.sqrt(level / 3 / max(b - a, 1)), 4 * np.sqrt(level / 3))
        if np.linalg.norm(m - ref) > tol:
            keep[a:b] = False
    return keep


def segments_from_mask(mask: np.ndarray, t: np.ndarray, min_samples: int) -> list[tuple[int, int]]:
    """Runs of True at least ``min_samples`` long, as (i0, i1) with i1 exclusive."""
    m = np.concatenate([[False], np.asarray(mask, bool), [False]])
    d = np.diff(m.astype(int))
    starts = np.flatnonzero(d == 1)
    ends = np.flatnonzero(d == -1)
    return [(int(a), int(b)) for a, b in zip(starts, ends, strict=False) if b - a >= min_samples]


def detect_static(
    rec,
    *,
    window_s: float = 1.0,
    k: float = 4.0,
    init_s: float | None = None,
    min_duration_s: float = 1.0,
    use: tuple[str, ...] = ("acc", "gyr"),
) -> list[StaticSegment]:
    """Still segments of a Recording (channels in ``use`` that are present decide).

    Returns segments at least ``min_duration_s`` long with the mean and standard deviation of
    each triad. ``k`` multiplies the noise variance to give the threshold (imu_tk's multiplier).
    """
    chans = {c: getattr(rec, c) for c in use if getattr(rec, c, None) is not None}
    if not chans:
        raise CalibrationError(
            f"static detection needs one of the channels {', '.join(use)}; this recording has {', '.join(rec.channels)}",
            ru=f"для поиска участков покоя нужен один из каналов {', '.join(use)}; в этой записи есть {', '.join(rec.channels)}",
        )
    mask = static_mask(
        rec.t, chans.get("acc"), chans.get("gyr"), window_s=window_s, k=k, init_s=init_s
    )
    rate = mean_rate(rec.t)
    out = []
    for i0, i1 in segments_from_mask(mask, rec.t, max(3, int(round(min_duration_s * rate)))):
        seg = StaticSegment(i0, i1, float(rec.t[i0]), float(rec.t[i1 - 1]))
        for c in ("acc", "gyr", "mag"):
            v = getattr(rec, c, None)
            if v is not None:
                setattr(seg, c, v[i0:i1].mean(axis=0))
                if c in ("acc", "gyr"):
                    setattr(seg, c + "_std", v[i0:i1].std(axis=0, ddof=1))
        out.append(seg)
    return out


def face_of(direction: np.ndarray, tol_deg: float = 20.0) -> str | None:
    """ "+x" ... "-z" when the unit vector is within tol_deg of a body axis, else None."""
    u = np.asarray(direction, float)
    u = u / np.linalg.norm(u)
    j = int(np.argmax(np.abs(u)))
    if abs(u[j]) < np.cos(np.radians(tol_deg)):
        return None
    return ("+" if u[j] > 0 else "-") + "xyz"[j]


def group_poses(
    segments: list[StaticSegment], tol_deg: float = 5.0, face_tol_deg: float = 20.0
) -> list[Pose]:
    """Merge static segments whose acceleration directions agree within tol_deg into poses."""
    groups: list[list[StaticSegment]] = []
    for s in segments:
        if s.acc is None:
            raise CalibrationError(
                "grouping poses needs the accelerometer channel",
                ru="для группировки положений нужен канал акселерометра",
            )
        u = s.acc / np.linalg.norm(s.acc)
        for g in groups:
            v = g[0].acc / np.linalg.norm(g[0].acc)
            if np.degrees(np.arccos(np.clip(u @ v, -1, 1))) < tol_deg:
                g.append(s)
                break
        else:
            groups.append([s])
    poses = []
    for g in groups:
        n = sum(s.n for s in g)
        acc = sum(s.acc * s.n for s in g) / n
        poses.append(Pose(g, acc, n, sum(s.duration for s in g), face_of(acc, face_tol_deg)))
    return poses


def faces(
    poses: list[Pose], min_duration_s: float = 2.0
) -> tuple[dict[str, Pose], list[str], list[Text]]:
    """The longest pose of each face, and the faces that are missing or too short.

    Returns (found, missing, too_short): found maps "+x" ... to its Pose (only those held at
    least ``min_duration_s``); too_short lists faces seen but held for less, each with how
    long (a Text: "+x (1.7 s)").
    """
    found: dict[str, Pose] = {}
    short: dict[str, float] = {}
    for p in poses:
        if p.face is None:
            continue
        if p.duration >= min_duration_s:
            if p.face not in found or p.n > found[p.face].n:
                found[p.face] = p
        else:
            short[p.face] = max(short.get(p.face, 0.0), p.duration)
    missing = [f for f in FACES if f not in found and f not in short]
    too_short = [
        Text("{f} ({d:.1f} s)", "{f} ({d:.1f} с)", f=f, d=short[f])
        for f in FACES
        if f in short and f not in found
    ]
    return found, missing, too_short
