"""The one way to apply calibrations to a recording (docs/DESIGN.md, "Applying calibrations").

``apply(recording, calibrations)`` is what ``imukit apply``, ``imukit fuse --cal`` and every other
caller use. The order is the model's, whatever order the files come in:

1. thermal corrections (stage 0), each on its sensor's raw readings at the recorded temperature;
2. triad calibrations (stage 1): acc, then mag, then gyr, so that a gyroscope's g-sensitivity can
   use the calibrated specific force when its file says it was fitted with it.

Each calibration class says what it needs besides its own channel (``needs``: "temp" for a thermal
correction, "acc" for g-sensitivity) and applies itself (``apply_in(channels, raw)``).

A calibration whose file records another sensor than the recording states (``calib.identity``) is
still applied, with a warning in the result's ``meta["calibrated"]["warnings"]`` (``warnings_of``);
so is a magnetometer calibration that leaves the field strength less steady than it was, and a
gyroscope calibration fitted on a recording that was not still (its fit's ``not_still_dps``: a
file written before ``fit_gyro`` refused such recordings).
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from imukit.calib.identity import mismatch
from imukit.errors import CalibrationError
from imukit.i18n import Text
from imukit.recording import Recording

SENSOR_ORDER = ("acc", "mag", "gyr")


def ordered(calibrations: Iterable) -> list:
    """The calibrations in the order they are applied: by stage, then acc, mag, gyr."""
    cals = list(calibrations)
    seen: set[tuple[str, str]] = set()
    for c in cals:
        key = (c.kind, c.sensor)
        if key in seen:
            raise CalibrationError(
                f"two {c.kind} calibrations for {c.sensor}; give one per sensor and kind",
                ru=f"две калибровки вида {c.kind} для {c.sensor}; нужна одна на датчик и вид",
            )
        seen.add(key)
    return sorted(cals, key=lambda c: (c.stage, SENSOR_ORDER.index(c.sensor)))


def apply(recording: Recording, calibrations: Iterable) -> Recording:
    """The recording with every calibration applied in the model's order (module docstring).

    Raises CalibrationError for two calibrations of one sensor and kind or one already applied
    (the recording's ``meta["calibrated"]``), and the recording's own error
    (``Recording.require``) when a channel a calibration needs is missing. The result's
    ``meta["calibrated"]["applied"]`` lists what has been applied, as "kind:sensor", and
    ``meta["calibrated"]["warnings"]`` ({"en", "ru"} each; read them with ``warnings_of``) says which
    calibration was made with another sensor than the recording's.
    """
    cals = ordered(calibrations)
    before = dict(recording.meta.get("calibrated") or {})
    done = set(before.get("applied") or [])
    for c in cals:
        recording.require(c.sensor, *c.needs)
        if f"{c.kind}:{c.sensor}" in done:
            raise CalibrationError(
                f"the recording already has the {c.kind} calibration of {c.sensor} applied; give the raw recording",
                ru=f"к записи уже применена калибровка {c.sensor} вида {c.kind}; укажите исходную запись",
            )
    channels = {name: getattr(recording, name) for name in recording.channels}
    applied = []
    for c in cals:
        channels[c.sensor] = c.apply_in(channels, recording)
        applied.append(f"{c.kind}:{c.sensor}")
    meta = dict(recording.meta)
    meta["calibrated"] = {**before, "applied": [*(before.get("applied") or []), *applied]}
    other = [m.to_dict() for m in (mismatch(c, recording.meta) for c in cals) if m is not None]
    for c in cals:  # an offset from a walk (an older file: fit_gyro now refuses those)
        spread = (getattr(c, "fit", None) or {}).get("not_still_dps")
        if spread:
            other.append(
                Text(
                    "this gyro calibration was fitted on a recording that was not still (its "
                    "still segments' rates differ by {s:.3g} °/s RMS): its offset is not the "
                    "gyro's; calibrate again from the board set down still",
                    "эта калибровка гироскопа сделана по записи, где плата не была неподвижна "
                    "(скорости на участках покоя расходятся на {s:.3g} °/с, СКО): смещение — не "
                    "гироскопа; откалибруйте заново по записи, где плата лежит неподвижно",
                    s=float(spread),
                ).to_dict()
            )
    if any(c.sensor == "mag" and c.stage == 1 for c in cals):
        worse = _field_spread_grew(recording.mag, channels["mag"])
        if worse is not None:
            other.append(worse.to_dict())
    if other:
        meta["calibrated"]["warnings"] = [*(before.get("warnings") or []), *other]
    for c in cals:  # a field in arbitrary units is now on the calibration's nominal scale
        if c.sensor == "mag" and getattr(c, "au_scale_uT", None) is not None:
            meta["mag_au_scale_uT"] = c.au_scale_uT
    changed = {c.sensor: channels[c.sensor] for c in cals}
    return recording.replace(meta=meta, **changed)


SPREAD_GROWTH = 1.5
"""A magnetometer calibration that leaves |m| this many times as spread as it found it (and by
more than 1 % of the field) is warned about: on its own sensor it makes |m| steadier."""


def _field_spread_grew(raw, calibrated) -> Text | None:
    before, after = np.linalg.norm(raw, axis=1), np.linalg.norm(calibrated, axis=1)
    s0, s1 = float(np.std(before)), float(np.std(after))
    if s1 > SPREAD_GROWTH * s0 and s1 > 0.01 * float(np.median(after)):
        return Text(
            "the field strength is less steady after the magnetometer calibration (spread "
            "{s0:.2f} -> {s1:.2f} µT, median {m0:.1f} -> {m1:.1f} µT): it may be another "
            "sensor's calibration, or iron near this recording",
            "после калибровки магнитометра модуль поля менее постоянен (разброс {s0:.2f} -> "
            "{s1:.2f} мкТл, медиана {m0:.1f} -> {m1:.1f} мкТл): возможно, калибровка от другого "
            "датчика или рядом с этой записью было железо",
            s0=s0,
            s1=s1,
            m0=float(np.median(before)),
            m1=float(np.median(after)),
        )
    return None


def warnings_of(recording: Recording) -> list[Text]:
    """What ``apply`` warned about this recording (a calibration made with another sensor)."""
    items = (recording.meta.get("calibrated") or {}).get("warnings") or []
    return [Text.from_dict(w) for w in items if isinstance(w, str) or "en" in w]
