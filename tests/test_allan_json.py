"""The Allan JSON contract lives with AllanResult (docs/DESIGN.md) and is written atomically."""

from __future__ import annotations

import json

import numpy as np

from imukit.analysis.allan import JSON_FORMAT, allan_recording
from imukit.analysis.noise import identify_noise, si_units
from imukit.recording import Recording


def test_the_document_is_written_whole_and_per_axis(tmp_path):
    rng = np.random.default_rng(1)
    n = 20_000
    rec = Recording(np.arange(n) / 100.0, gyr=rng.normal(0, 1e-3, (n, 3)))
    result = allan_recording(rec, "gyr")
    path = result.save_json(
        tmp_path / "a.json", "still.csv", identify_noise(result), si_units("gyr")
    )
    assert not (tmp_path / "a.json.part").exists()
    doc = json.loads(path.read_text(encoding="utf-8"))
    assert doc["format"] == JSON_FORMAT and doc["version"] == 1 and doc["channel"] == "gyr"
    assert doc["axes"] == ["x", "y", "z"] and set(doc["dev"]) == {"x", "y", "z"}
    assert len(doc["dev"]["x"]) == len(doc["tau_s"]) and "units" in doc
    # white noise of σ = 1e-3 rad/s at 100 Hz: N = σ/√rate
    assert abs(doc["terms"]["x"]["random_walk"] / 1e-4 - 1) < 0.1
