"""The shipped datasets: they open, carry their true parameters, and are what the script makes."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from imukit import datasets
from imukit.errors import ImukitError
from imukit.io.reader import load
from imukit.recording import Recording
from imukit.resources import data_dir

NAMES = ["static", "six_position", "turntable", "tumble", "thermal_ramp", "walk", "stairs"]


@pytest.fixture(scope="module")
def shipped():
    """datasets.load, once a dataset for this module (static's 120 000 rows take a second)."""
    cache = {}

    def get(name):
        if name not in cache:
            cache[name] = datasets.load(name)
        return cache[name]

    return get


def test_names_and_catalog_list_every_dataset():
    assert datasets.names() == NAMES
    infos = datasets.catalog()
    assert [d.name for d in infos] == NAMES
    assert all(d.description and d.description_ru for d in infos)
    with pytest.raises(ImukitError, match="datasets: static"):
        datasets.load("nope")


@pytest.mark.parametrize("name", NAMES)
def test_each_dataset_opens_with_its_rate_channels_and_truth(name, shipped):
    rec = shipped(name)
    info = datasets.info(name)
    truth = datasets.truth(name)
    assert isinstance(rec, Recording)
    assert tuple(rec.channels) == info.channels
    assert rec.sample_rate == info.rate_hz
    assert len(rec) == int(np.ceil(info.duration * info.rate_hz - 1e-9))
    assert rec.meta["dataset"] == name and rec.meta["seed"] == info.seed
    assert truth["seed"] == info.seed and truth["motion"] == info.motion
    assert set(info.channels) <= set(truth["units"])
    assert datasets.path(name).stat().st_size < 3e6


def test_the_static_dataset_is_long_enough_for_allan_deviation():
    info = datasets.info("static")
    assert info.duration >= 1200 and info.rate_hz >= 100


def test_truth_sidecar_holds_the_error_model_that_made_the_data(shipped):
    from imukit.sensors.models import TriadModel

    truth = datasets.truth("static")
    rec = shipped("static")
    tr = datasets.truth_series("static")
    g = truth["imu"]["gyr"]
    # the deterministic part of the sidecar's model, applied to the true inputs, is the mean
    model = TriadModel.from_dict(g).without("noise", "flicker", "random_walk", "quantization")
    want = model.measure(
        tr.omega, rec.dt, temp=tr.temp, supply_v=truth["imu"]["supply_v"], accel=tr.specific_force
    )
    sigma = np.asarray(g["noise_density"]) * np.sqrt(rec.sample_rate)
    b, k = np.asarray(g["bias_instability"]), np.asarray(g["bias_random_walk"])
    tol = 4 * sigma / np.sqrt(len(rec)) + 3 * b + 3 * k * np.sqrt(rec.duration / 3)
    np.testing.assert_array_less(np.abs(rec.gyr.mean(axis=0) - want.mean(axis=0)), tol)
    assert np.abs(want.mean(axis=0) - g["offset"]).max() > 1e-4  # g-sensitivity is in the model too
    mag = datasets.truth("tumble")["imu"]["mag"]
    assert (
        mag["hard_iron"] == datasets.TUMBLE_HARD_IRON_UT
        and mag["soft_iron"] == datasets.TUMBLE_SOFT_IRON
    )


def test_truth_series_recomputes_the_ground_truth(shipped):
    tr = datasets.truth_series("six_position")
    rec = shipped("six_position")
    assert len(tr) == len(rec)
    np.testing.assert_allclose(tr.t, rec.t, atol=1e-9)
    faces = [s for s in tr.segments_of("static")]
    assert [s.label for s in faces] == ["+z", "-z", "+x", "-x", "+y", "-y"]
    walk = datasets.truth_series("walk")
    np.testing.assert_allclose(walk.pos[-1], walk.pos[0], atol=1e-9)


# static is 20 min at 100 Hz: writing it (7 digits a number, gzip -9) takes most of the script's
# time, so it is checked as the script builds it, to the 7 digits the file keeps
WRITTEN = [n for n in NAMES if n != "static"]


@pytest.mark.slow
def test_shipped_files_are_what_the_script_makes(tmp_path):
    # regenerate into tmp with the committed script, then compare the numbers
    sys.path.insert(0, str(data_dir("datasets")))
    try:
        import make_datasets
    finally:
        sys.path.pop(0)
    make_datasets.main([*WRITTEN, "--out", str(tmp_path)])
    for name in WRITTEN:
        shipped = datasets.load(name)
        fresh = load(tmp_path / f"{name}.csv.gz")
        assert shipped.channels == fresh.channels
        np.testing.assert_array_equal(shipped.as_table(), fresh.as_table())
        assert (tmp_path / f"{name}.truth.json").read_text() == (
            data_dir("datasets") / f"{name}.truth.json"
        ).read_text()
    assert (tmp_path / "README.md").read_text() == (data_dir("datasets") / "README.md").read_text()


def test_the_shipped_static_file_is_what_the_script_builds(shipped):
    import json

    rec, _, truth = datasets.build("static")  # what make_datasets writes, before it is written
    assert shipped("static").channels == rec.channels
    # "%.7g" rounds each number by at most half a unit in its 7th digit
    assert datasets.FORMAT_DIGITS == "%.7g"
    table = shipped("static").as_table()
    np.testing.assert_allclose(table, rec.as_table(), rtol=5e-7 * (1 + 1e-9), atol=0)
    sidecar = (data_dir("datasets") / "static.truth.json").read_text()
    assert json.loads(sidecar) == json.loads(json.dumps(truth))
