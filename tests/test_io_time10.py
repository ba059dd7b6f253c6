"""Time stamps as loggers write them: --even-time keeps the segments; date-times; a maker's clocks."""

from pathlib import Path

import pytest

from imukit.io.reader import even_time, load

DATA = Path(__file__).parent / "data"
XPLUS = DATA / "ncsu_microstrain_6faces" / "xplus_raw.csv.gz"  # 4 segments: 1024, 2, 9, 484


@pytest.fixture(scope="module")
def xplus():
    return load(XPLUS), load(XPLUS, even_time=True)


def _cuts(rec):
    return [(s.start, s.stop, s.reason) for s in rec.segments()]


def test_even_time_keeps_the_segments_and_the_rate(xplus, tmp_path):
    # The even stamps no longer show a 2-sample segment between two gaps: looking for gaps
    # again in them merged it with the next (3 segments, 1002.7 Hz instead of 1006.7 Hz).
    stamped, even = xplus
    assert _cuts(stamped) == [(0, 1024, "start"), (1024, 1026, "gap"), (1026, 1035, "gap"),
                              (1035, 1519, "gap")]  # fmt: skip
    assert _cuts(even) == _cuts(stamped)
    assert even.sample_rate == pytest.approx(stamped.sample_rate, rel=1e-12)
    for a, b in zip(stamped.segments(), even.segments(), strict=True):
        assert (a.t0, a.t1) == pytest.approx((b.t0, b.t1), abs=1e-12)  # ends where stamped
    assert _cuts(even_time(stamped)) == _cuts(stamped)  # the one used by fuse and calibrate
    # a piece keeps its gaps where its samples went; a saved file keeps them
    assert _cuts(even.select(slice(1000, 1100))) == [(0, 24, "start"), (24, 26, "gap"),
                                                     (26, 35, "gap"), (35, 100, "gap")]  # fmt: skip
    again = load(even.save(tmp_path / "even.npz"))
    assert _cuts(again) == _cuts(stamped)
