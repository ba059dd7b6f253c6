"""Fusion on real motion-capture data: BROAD trials (Laidig et al. 2021), scored as BROAD scores.

The published figures are those of BROAD's own Madgwick run (with its bx/bz bug) at the best
β per trial (realdata/vectors/broad_madgwick_rmse.json); the filters here, with one set of
default settings for every trial, must beat them. Measured (benchmarks/fusion.md): Madgwick
1.21° / 2.57° / 2.62° on trials 02 / 07 / 32; the tolerances leave 20-30 % of room.
"""

from __future__ import annotations

import json
import math

import pytest

from imukit.fusion.evaluate import evaluate_broad, load_broad_trial


@pytest.fixture(scope="module")
def published(refdata):
    return json.loads((refdata / "vectors" / "broad_madgwick_rmse.json").read_text())["trials"]


@pytest.fixture(scope="module")
def trial02(realdata):
    return load_broad_trial(realdata / "broad" / "02_undisturbed_slow_rotation_B.csv.gz")


@pytest.fixture(scope="module")
def trial32(realdata):
    return load_broad_trial(realdata / "broad" / "32_disturbed_attached_magnet_1cm.csv.gz")


def test_broad_metric_reads_the_movement_phase(trial02):
    assert len(trial02.rec) == 53240
    assert 0.5 < trial02.movement.mean() < 0.7
    assert trial02.rec.sample_rate == pytest.approx(285.714, rel=1e-5)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["complementary", "mahony", "madgwick"])
def test_slow_rotation_beats_the_published_madgwick(trial02, published, name):
    best = published["trial_02_undisturbed_slow_rotation_B"]["best_total_rmse_deg"]  # 1.48°
    r = evaluate_broad(trial02, name)
    assert r["total_rmse_deg"] < best, r
    if name == "madgwick":
        assert r["total_rmse_deg"] < 1.5 and r["inclination_rmse_deg"] < 0.7


@pytest.mark.slow
def test_attached_magnet_rejection_keeps_the_heading(trial32, published):
    best = published["trial_32_disturbed_attached_magnet_1cm"]["best_total_rmse_deg"]  # 9.95°
    on = evaluate_broad(trial32, "madgwick")
    off = evaluate_broad(
        trial32, "madgwick", mag_rejection_norm=math.inf, mag_rejection_dip_deg=math.inf
    )
    assert on["heading_rmse_deg"] < 3.0, on
    assert off["heading_rmse_deg"] > 2.5 * on["heading_rmse_deg"], off
    assert on["total_rmse_deg"] < best / 3
