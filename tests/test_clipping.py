"""imukit.analysis.clipping: samples at a sensor's range limit, raw or calibrated, whole or streamed."""

from __future__ import annotations

import math

import numpy as np
import pytest

from imukit.analysis.clipping import (
    GYR_FLOOR,
    LimitWatch,
    clipped_axes,
    clipping,
    range_limits,
)

RATE = 100.0
LIMIT = math.radians(250.0)


def spins(peaks_dps, duration=1.0, rest=2.0, noise_dps=0.3, seed=0):
    """Times (N,) and a gyro (N, 3) rad/s: rests, then one sin² burst of rotation about z per peak."""
    rng = np.random.default_rng(seed)
    n = int((rest + len(peaks_dps) * (duration + rest)) * RATE)
    t = np.arange(n) / RATE
    w = np.zeros((n, 3))
    for k, p in enumerate(peaks_dps):
        t0 = rest + k * (duration + rest)
        on = (t >= t0) & (t < t0 + duration)
        w[on, 2] = math.radians(p) * np.sin(math.pi * (t[on] - t0) / duration) ** 2
    return t, w + rng.normal(0.0, math.radians(noise_dps), w.shape)


def calibrated(raw, seed=1):
    """A factory calibration after the converter: scale and cross-axis terms, so a clipped axis
    reads its limit plus a little of the others (RepoIMU's Xsens wobbles by 0.3 % that way)."""
    m = np.eye(3) + np.random.default_rng(seed).normal(0.0, 0.01, (3, 3))
    return raw @ m.T


def test_a_raw_axis_at_its_limit_in_repeated_runs_clips():
    t, w = spins([400, 420, 390, 410])
    at, top = clipped_axes(t, np.clip(w, -LIMIT, LIMIT), GYR_FLOOR)
    assert top[2] == pytest.approx(LIMIT)
    assert not at[:, :2].any()
    # each burst is above 250 °/s for 2·asin(√(1 − 250/p))/π of its second
    expect = sum(
        int(2 * math.asin(math.sqrt(1 - 250 / p)) / math.pi * RATE) for p in (400, 420, 390, 410)
    )
    assert abs(at[:, 2].sum() - expect) <= 8


def test_a_calibrated_limit_that_wobbles_is_found_by_its_plateaus():
    t, w = spins([400, 420, 390, 410])
    cal = calibrated(np.clip(w, -LIMIT, LIMIT))
    a = np.abs(cal[:, 2])
    assert (a >= a.max() * (1 - 1e-6)).sum() < 3  # no exact repeats left to find
    mask, top = clipping(t, cal, GYR_FLOOR)
    assert top == pytest.approx(LIMIT, rel=0.03)
    assert mask.sum() > 4 * 30  # every burst spends 0.4–0.5 s at the limit


def test_peaks_that_do_not_repeat_are_no_limit():
    # above the floor, 1 s bursts whose tops stay within 0.5 % for ~45 ms, each a different height
    t, w = spins([400, 380, 360, 340, 320, 300])
    at, _ = clipped_axes(t, w, GYR_FLOOR)
    assert not at.any()
    assert range_limits(t, gyr=w) == []


def test_one_plateau_alone_is_no_limit():
    # a steady spin held for 3 s (or a slow output data rate holding a peak) is one run, once
    t = np.arange(1000) / RATE
    w = np.zeros((1000, 3))
    w[300:600, 0] = math.radians(300.0)
    assert not clipping(t, w, GYR_FLOOR)[0].any()
    w[700:720, 0] = math.radians(300.0)  # twice, each for 0.2 s: that is a limit
    assert clipping(t, w, GYR_FLOOR)[0].sum() == 320


def test_a_plateau_must_last():
    # four peaks within 0.2 % of one height, each within the band for 4 samples (30 ms): a fast
    # motion repeated, not a limit
    t = np.arange(1000) / RATE
    w = np.zeros((1000, 3))
    for j, s in enumerate((100, 300, 500, 700)):
        w[s : s + 4, 1] = math.radians(300.0) * (1 - 0.0005 * j - 0.001 * np.arange(4))
    assert not clipping(t, w, GYR_FLOOR)[0].any()


def test_below_the_floor_nothing_clips_and_nan_is_never_at_the_limit():
    t, w = spins([150, 150, 150])  # a slow motion's top repeats: no sensor clips at 150 °/s
    assert not clipping(t, np.clip(w, -math.radians(140), math.radians(140)), GYR_FLOOR)[0].any()
    t, w = spins([400, 420, 390])
    w = np.clip(w, -LIMIT, LIMIT)
    w[5] = np.nan
    mask, top = clipping(t, w, GYR_FLOOR)
    assert top == pytest.approx(LIMIT) and not mask[5]


def test_range_limits_names_the_channel_axes_and_first_sample():
    t, w = spins([400, 420, 390])
    acc = np.tile([0.0, 0.0, 9.81], (len(t), 1))
    (c,) = range_limits(t, acc, np.clip(w, -LIMIT, LIMIT))
    assert (c.channel, c.axes) == ("gyr", "z")
    first = np.flatnonzero(np.abs(np.clip(w, -LIMIT, LIMIT)[:, 2]) >= LIMIT * (1 - 1e-6))[0]
    assert c.start == pytest.approx(t[first])
    assert c.to_dict()["samples"] == c.samples
    en, ru = c.warning().render("en"), c.warning().render("ru")
    assert "gyro is at its range limit (±250 °/s, z)" in en and "±2000 °/s" in en
    assert "гироскоп упирается в предел диапазона (±250 °/с, z)" in ru


def test_a_stream_fed_in_blocks_gives_the_whole_records_answer():
    t, w = spins([400, 420, 390, 410])
    for raw in (np.clip(w, -LIMIT, LIMIT), calibrated(np.clip(w, -LIMIT, LIMIT)), w):
        acc = np.tile([0.0, 0.0, 9.81], (len(t), 1))
        acc[::97, 0] = 50.0  # shocks above the accelerometer's floor, spread over the blocks
        watch = LimitWatch()
        cuts = np.sort(np.random.default_rng(2).choice(len(t), 60, replace=False))
        for a, b in zip(np.r_[0, cuts], np.r_[cuts, len(t)], strict=True):
            watch.feed(t[a:b], acc[a:b], raw[a:b])
        assert watch.clips() == range_limits(t, acc, raw)
    assert watch.clips()[0].channel == "acc"  # w itself does not clip; the 50 m/s² repeats do


# BROAD's nine trials are one sensor on one rig, 3.5 MB each: trial 02 in the default run, all
# nine in the sweep (`pytest -m sweep`)
@pytest.mark.slow
@pytest.mark.parametrize(
    "every_broad_trial", [False, pytest.param(True, marks=pytest.mark.sweep)], ids=["02", "all"]
)
def test_the_real_recordings_clip_only_where_the_sensor_was_pinned(
    realdata, refdata, every_broad_trial
):
    # every real recording with acc and gyr: the one that clips is sunsided's full-sphere MPU6050,
    # whose gyro x sits at exactly ±250.1 °/s (the ±32768 counts of its ±250 °/s range) for
    # 0.08 s and 0.12 s; BROAD, x-io, VQF, NCSU, gaitmap and the static logs do not
    from imukit.io.reader import load

    found, seen = {}, set()
    for root in (realdata, refdata):
        for path in sorted(root.rglob("*.csv*")):
            name = path.relative_to(root).as_posix()
            if name in seen:  # tests/data holds copies of some of realdata's files: read once
                continue
            seen.add(name)
            if path.parent.name == "broad" and not (every_broad_trial or path.name[:3] == "02_"):
                continue
            try:
                rec = load(path)
            except Exception:  # not a recording of acc and gyr (a magnetometer, a mocap track)
                continue
            if rec.acc is not None and rec.gyr is not None:
                found[name] = range_limits(rec.t, rec.acc, rec.gyr)
    assert len(found) >= (25 if every_broad_trial else 17)
    clips = {k: v for k, v in found.items() if v}
    (c,) = clips.pop("sunsided_mpu6050_hmc5883l/full_sphere_mpu6050.csv.gz")
    assert clips == {}
    assert (c.channel, c.axes) == ("gyr", "x")
    assert math.degrees(c.limit) == pytest.approx(32768 / 131, abs=0.01)


def test_one_side_clipping_after_an_offset_was_subtracted():
    # a ±250 °/s gyro whose maker's calibration subtracted a +5 °/s offset: the limits become
    # +245 and −255 °/s. Positive bursts clip at +245 four times; one negative burst peaks at
    # −250 °/s without clipping. The largest |value| is that one peak, and the clipped side,
    # 2 % below it, was not seen
    t, w = spins([400, 420, 390, 410, -250])
    offset = math.radians(5.0)
    w = np.clip(w, -LIMIT, LIMIT) - offset
    at, top = clipped_axes(t, w, GYR_FLOOR)
    assert at[:, 2].any() and not at[:, :2].any()
    assert top[2] == pytest.approx(LIMIT - offset)
    assert np.all(w[at[:, 2], 2] > 0)  # only the clipped side, not the negative peak
    (clip,) = range_limits(t, gyr=w)
    assert clip.axes == "z" and clip.limit == pytest.approx(LIMIT - offset)
    # each side alone is held to the same tests: one burst of each sign is no limit
    t, w = spins([400, -400])
    assert not clipped_axes(t, np.clip(w, -LIMIT, LIMIT) - offset, GYR_FLOOR)[0].any()
