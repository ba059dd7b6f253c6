"""Pedestrian ZUPT on x-io's two REAL closed-loop walks (tests/data/footwalk_xio, MIT).

An NGIMU on the foot at 400 Hz, a ~25 m and a ~60 m loop that end where they began (the truth
is the start point). These are the recordings issue 13 quotes (imukit 0.1 ended 48.8 m and
462 m away); they were not used while the detector and filter were built (on gaitmap's walks)
and nothing is set per file. Targets: within 0.75 m for ~25 m and 0.5 m for ~60 m (goals 0.1 m
and 0.4 m). x-io's own method ends 0.082 m / 0.421 m away in 3-D, 0.057 / 0.360 m horizontally.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from imukit.analysis.zupt import navigate
from imukit.errors import AnalysisError
from imukit.io.reader import load

DATA = Path(__file__).parent / "data" / "footwalk_xio"


@pytest.fixture(scope="module")
def walks():
    out = {}
    for name in ("short", "long"):
        rec = load(DATA / f"{name}_walk.csv.gz")
        out[name] = (rec, navigate(rec.t, rec.acc, rec.gyr))
    return out


@pytest.mark.slow
@pytest.mark.parametrize(
    "name, target, stances, path",
    [("short", 0.75, (15, 20), (20.0, 26.0)), ("long", 0.5, (32, 40), (52.0, 62.0))],
)
def test_loop_closes_within_the_target(walks, name, target, stances, path):
    rec, w = walks[name]
    tk = w.track
    assert stances[0] <= tk.n_stances <= stances[1]
    assert path[0] <= tk.path_length <= path[1]
    assert tk.end_error_h < target, tk.end_error_h
    # the offset is learned standing (both walks start and end standing), and is small
    assert tk.stances.rest.any()
    assert np.all(np.abs(np.degrees(tk.stances.gyr_offset)) < 0.5)


@pytest.mark.slow
def test_long_goal_met(walks):
    assert walks["long"][1].track.end_error_h < 0.4


@pytest.mark.slow
def test_loops_end_near_their_start_height(walks):
    # flat loops: zero velocity held from the heel strike, while the forefoot was still coming
    # down, left +0.33 / +0.53 m (1.5–2 cm per stride); from where the foot has landed, +0.18 / +0.47
    up = {name: walk.track.end_offset[2] for name, (_, walk) in walks.items()}
    assert abs(up["short"]) < 0.25 and abs(up["long"]) < 0.5, up


@pytest.mark.slow
def test_the_short_gap_is_integrated_over_not_cut(walks):
    rec, w = walks["long"]
    # one 17.6 ms hole in the stamps (7 samples): the whole walk is navigated, the gap counted
    assert w.gaps == 1 and 0.015 < w.longest_gap < 0.02
    assert w.track.t[-1] == rec.t[-1]


@pytest.mark.slow
def test_a_long_gap_is_refused(walks):
    rec, _ = walks["short"]
    t = rec.t.copy()
    k = int(np.searchsorted(t, 20.0))
    t[k:] += 0.3  # 0.3 s missing in the middle of the walk
    with pytest.raises(AnalysisError, match=r"gap of 0\.3\d* s .*--segment N"):
        navigate(t, rec.acc, rec.gyr)


@pytest.mark.slow
def test_cli_navigates_the_whole_long_walk(run_cli, tmp_path):
    out_csv = tmp_path / "track.csv"
    code, out, err = run_cli("drift", DATA / "long_walk.csv.gz", "--zupt", "-o", out_csv)
    assert code == 0, err
    assert "using segment" not in err  # a 17.6 ms gap does not cut the walk
    assert "1 gap of up to 0.0176 s, integrated over on the file's own times" in " ".join(
        out.split()
    )
    rows = out_csv.read_text().splitlines()
    assert rows[0] == "t,E,N,U,vE,vN,vU,stance"
    assert float(rows[-1].split(",")[0]) == pytest.approx(70.73, abs=0.01)


@pytest.mark.slow
def test_plot_draws_the_track_drift_wrote(run_cli, tmp_path):
    # plot used to refuse it: 'no sensor column understood (not understood: E, N, U, ...)'
    track = tmp_path / "track.csv"
    code, out, err = run_cli("drift", DATA / "short_walk.csv.gz", "--zupt", "-o", track)
    assert code == 0, err
    assert "mid-step" not in out  # the whole walk ends standing: no warning (see the next test)
    for lang, words in (("en", "figure saved"), ("ru", "рисунок сохранён")):
        png = tmp_path / f"track-{lang}.png"
        code, out, err = run_cli("plot", track, "--save", png, "--lang", lang)
        assert code == 0 and words in out and png.stat().st_size > 10_000, (out, err)


@pytest.mark.slow
def test_cli_refuses_a_long_hole_instead_of_cutting_the_loop(run_cli, tmp_path):
    # a 1 s hole while walking: the loop cut to its longest segment would no longer end where it
    # began (it "ended" 6.3 m away); the command says so in one line and exits non-zero
    rec = load(DATA / "short_walk.csv.gz")
    t = rec.t.copy()
    t[t > 20.0] += 1.0
    bad = tmp_path / "hole.csv"
    rec.replace(t=t).save(bad)
    code, out, err = run_cli("drift", bad, "--zupt", "--lang", "ru")
    assert code == 1 and "Traceback" not in err
    last = err.strip().splitlines()[-1]
    assert "пропуск 1 с" in last and "--segment N" in last
    code, out, err = run_cli("drift", bad, "--zupt", "--segment", "1")
    assert code == 0 and "using segment 1 of 2" in err


@pytest.mark.slow
def test_cli_warns_when_the_recording_ends_mid_step(run_cli, tmp_path):
    rec = load(DATA / "short_walk.csv.gz")
    cut = tmp_path / "cut.csv"
    rec.between(None, 30.0).save(cut)  # stopped in the middle of the walk
    code, out, err = run_cli("drift", cut, "--zupt")
    flat = " ".join(out.split())
    assert code == 0 and "warning: the recording ends" in flat and "mid-step" in flat
    # the whole walk gets no such warning: test_plot_draws_the_track_drift_wrote, from its run
