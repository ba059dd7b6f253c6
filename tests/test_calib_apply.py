"""One way to apply calibrations: ``imukit.calib.apply``, used by ``imukit apply`` and ``fuse --cal``."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from imukit.calib import ThermalCalibration, TriadCalibration, apply, load_calibration
from imukit.errors import CalibrationError, DataFormatError
from imukit.recording import Recording

G_SENS = np.array([[2e-4, 0.0, 1e-4], [0.0, 3e-4, 0.0], [-1e-4, 0.0, 2.5e-4]])  # rad/s per m/s²


def _tumble(seconds: float = 20.0) -> Recording:
    """A simulated tumble of the course board with a temperature that drifts by 10 °C."""
    from imukit.sim import simulate
    from imukit.sim.motions import tumble

    rec, _ = simulate(tumble(duration=seconds), "course", rate_hz=100.0, rng=3)
    return rec.replace(temp=25.0 + 10.0 * rec.t / rec.t[-1])


def _calibrations(g_input: str = "raw") -> list:
    acc_thermal = ThermalCalibration(
        "acc",
        "m/s^2",
        25.0,
        [[0.0, 0.01, 1e-4], [0.0, -0.02, 0.0], [0.0, 0.015, 0.0]],
        [[1.0, 2e-4, 0.0], [1.0, -1e-4, 0.0], [1.0, 1e-4, 0.0]],
        (20.0, 40.0),
        {"method": "test"},
    )
    acc = TriadCalibration(
        [0.3, -0.2, 0.5],
        [1.02, 0.98, 1.01],
        [[1, 0.01, -0.02], [0.0, 1, 0.015], [0.0, 0.0, 1]],
        "acc",
        "m/s^2",
        {"method": "test"},
    )
    gyr = TriadCalibration(
        [0.3, -0.35, 0.25],
        [1.01, 0.99, 1.0],
        np.eye(3),
        "gyr",
        "rad/s",
        {"method": "test"},
        G_SENS,
        g_input,
    )
    return [acc_thermal, acc, gyr]


def test_the_order_is_the_models_whatever_order_they_are_given_in():
    rec = _tumble(5.0)
    thermal, acc, gyr = _calibrations()
    a = apply(rec, [gyr, acc, thermal])
    b = apply(rec, [thermal, acc, gyr])
    assert np.array_equal(a.acc, b.acc) and np.array_equal(a.gyr, b.gyr)
    # thermal first, then the triad: the written order of the model
    assert np.array_equal(a.acc, acc.apply(thermal.apply(rec.acc, rec.temp)))
    assert a.meta["calibrated"]["applied"] == ["thermal:acc", "triad:acc", "triad:gyr"]


@pytest.mark.parametrize("g_input", ["raw", "calibrated"])
def test_g_sensitivity_uses_the_accelerometer_signal_it_was_fitted_with(g_input):
    rec = _tumble(5.0)
    thermal, acc, gyr = _calibrations(g_input)
    out = apply(rec, [thermal, acc, gyr])
    f = rec.acc if g_input == "raw" else out.acc
    assert np.array_equal(out.gyr, gyr.apply(rec.gyr, accel=f))
    other = rec.acc if g_input == "calibrated" else out.acc
    assert not np.allclose(out.gyr, gyr.apply(rec.gyr, accel=other), rtol=0, atol=1e-9)


def test_the_g_sensitivity_input_is_kept_in_the_file(tmp_path):
    _, _, gyr = _calibrations("calibrated")
    path = gyr.save(tmp_path / "gyr.json")
    assert json.loads(path.read_text())["g_sensitivity_input"] == "calibrated"
    assert load_calibration(path).g_sensitivity_input == "calibrated"
    doc = json.loads(path.read_text())
    del doc["g_sensitivity_input"]  # a file of imukit 0.1: fitted against the raw accelerometer
    path.write_text(json.dumps(doc))
    assert load_calibration(path).g_sensitivity_input == "raw"
    doc["g_sensitivity_input"] = "filtered"
    path.write_text(json.dumps(doc))
    with pytest.raises(CalibrationError, match="raw or calibrated"):
        load_calibration(path)


def test_fit_gyro_records_which_accelerometer_it_saw():
    from imukit.calib import fit_gyro
    from imukit.sim import simulate
    from imukit.sim.motions import static

    rec, _ = simulate(static(duration=10.0), "course", rng=1)
    assert fit_gyro(rec).g_sensitivity_input == "raw"
    _, acc, _ = _calibrations()
    assert fit_gyro(apply(rec, [acc])).g_sensitivity_input == "calibrated"


def test_kinds_are_loaded_through_the_registry(tmp_path):
    thermal, acc, _ = _calibrations()
    assert isinstance(load_calibration(thermal.save(tmp_path / "t.json")), ThermalCalibration)
    assert isinstance(load_calibration(acc.save(tmp_path / "a.json")), TriadCalibration)
    doc = acc.to_dict() | {"kind": "hexad"}
    (tmp_path / "h.json").write_text(json.dumps(doc))
    with pytest.raises(CalibrationError, match="unknown calibration kind 'hexad'"):
        load_calibration(tmp_path / "h.json")


def test_refusals_are_clear():
    rec = _tumble(5.0)
    thermal, acc, gyr = _calibrations()
    with pytest.raises(CalibrationError, match="two triad calibrations for acc"):
        apply(rec, [acc, acc])
    with pytest.raises(DataFormatError, match="no temp channel"):
        apply(rec.replace(temp=None), [thermal])
    with pytest.raises(DataFormatError, match="no acc channel"):
        apply(rec.replace(acc=None), [gyr])
    with pytest.raises(CalibrationError, match="already has the triad calibration of acc"):
        apply(apply(rec, [acc]), [acc])


@pytest.mark.parametrize("reverse", [False, True], ids=["given-order", "reversed"])
def test_apply_then_fuse_equals_fuse_cal(run_cli, tmp_path, reverse):
    """The CLI's two paths: `imukit apply` (saved as .npz) then `fuse`, and `fuse --cal`."""
    rec = _tumble()
    raw = rec.save(tmp_path / "raw.npz")
    cals = [c.save(tmp_path / f"{c.kind}_{c.sensor}.json") for c in _calibrations()]
    if reverse:
        cals = cals[::-1]
    cal_args = [a for c in cals for a in ("--cal", c)]
    code, _, err = run_cli("fuse", raw, *cal_args, "--no-mag", "-o", tmp_path / "direct.csv")
    assert code == 0, err
    code, _, err = run_cli("apply", *cals, raw, "-o", tmp_path / "calibrated.npz")
    assert code == 0, err
    code, _, err = run_cli(
        "fuse", tmp_path / "calibrated.npz", "--no-mag", "-o", tmp_path / "two_step.csv"
    )
    assert code == 0, err
    direct = np.loadtxt(tmp_path / "direct.csv", delimiter=",", comments="#", skiprows=3)
    two_step = np.loadtxt(tmp_path / "two_step.csv", delimiter=",", comments="#", skiprows=3)
    assert direct.shape == two_step.shape == (len(rec), 8)
    assert np.max(np.abs(direct[:, 1:5] - two_step[:, 1:5])) <= 1e-9
    # and the calibrations did something: the raw recording fuses elsewhere
    code, _, err = run_cli("fuse", raw, "--no-mag", "-o", tmp_path / "raw.csv")
    assert code == 0, err
    uncal = np.loadtxt(tmp_path / "raw.csv", delimiter=",", comments="#", skiprows=3)
    assert np.max(np.abs(uncal[:, 1:5] - direct[:, 1:5])) > 1e-3


def test_a_mag_calibration_that_spreads_the_field_is_warned_about(tmp_path, run_cli):
    # fitted on the HMC5883L sphere: on its own data |m| gets steadier (no warning); applied to
    # another sensor's rotation (a calibrated simulated tumble, |m| steady) it spreads |m| out
    data = Path(__file__).parent / "data" / "sunsided_mpu6050_hmc5883l" / "full_sphere_hmc5883l.csv"
    cal = tmp_path / "mag.json"
    assert run_cli("calibrate", "mag", data, "-o", cal)[0] == 0
    code, out, err = run_cli("apply", cal, data, "-o", tmp_path / "own.csv")
    assert code == 0 and "less steady" not in out + err
    sim = tmp_path / "tumble.csv"
    assert run_cli("simulate", "tumble", "--errors", "none", "-o", sim, "--seed", "3")[0] == 0
    code, out, err = run_cli("apply", cal, sim, "-o", tmp_path / "other.csv", "--lang", "ru")
    assert code == 0 and "менее постоянен" in " ".join((out + err).split())
