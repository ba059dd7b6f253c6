"""Bad input to calibrate / apply / fuse / drift / altitude / record: one clear line, exit 1, nothing lost."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from imukit.recording import Recording

G = 9.80665


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("bad")
    rng = np.random.default_rng(0)
    n = 2000
    t = np.arange(n) / 100.0
    acc = np.tile([0.0, 0.0, G], (n, 1)) + 0.01 * rng.standard_normal((n, 3))
    gyr = 0.001 * rng.standard_normal((n, 3))
    mag = np.tile([20.0, 0.0, -40.0], (n, 1)) + 0.3 * rng.standard_normal((n, 3))
    pressure = 101000.0 + 2.0 * rng.standard_normal(n)
    still = Recording(
        t, acc=acc, gyr=gyr, mag=mag, pressure=pressure, meta={"sample_rate_hz": 100.0}
    )
    out = {"dir": d, "still": still.save(d / "still.csv")}
    out["nomag"] = Recording(t, acc=acc, gyr=gyr, meta={"sample_rate_hz": 100.0}).save(
        d / "nomag.csv"
    )
    cal = {
        "format": "imukit-calibration",
        "version": 1,
        "kind": "triad",
        "sensor": "acc",
        "units": "m/s^2",
        "offset": [0.1, 0.0, 0.0],
        "scale": [1.0, 1.0, 1.0],
        "misalignment": np.eye(3).tolist(),
    }
    out["acc_cal"] = d / "acc.json"
    out["acc_cal"].write_text(json.dumps(cal))
    out["gyr_as_acc"] = d / "gyr_in_acc_units.json"
    out["gyr_as_acc"].write_text(json.dumps({**cal, "sensor": "gyr"}))
    out["foo_sensor"] = d / "foo.json"
    out["foo_sensor"].write_text(json.dumps({**cal, "sensor": "foo"}))
    out["mag_cal"] = d / "mag.json"
    out["mag_cal"].write_text(json.dumps({**cal, "sensor": "mag", "units": "uT"}))
    (d / "folder").mkdir()
    return out


def _one_line_error(code, err, *words):
    assert code == 1
    lines = [x for x in err.splitlines() if x.strip()]
    assert len(lines) == 1, err
    # the label follows the language of the message since the CLI speaks --lang
    assert lines[0].startswith(("imukit: error: ", "imukit: ошибка: "))
    assert "Traceback" not in err and "internal error" not in err
    for w in words:
        assert w in lines[0], lines[0]


def test_output_in_a_missing_folder_is_refused_before_the_fit(run_cli, files):
    out = files["dir"] / "no_such_folder" / "acc.json"
    code, stdout, err = run_cli("calibrate", "accel", files["still"], "-o", out, "--lang", "en")
    _one_line_error(code, err, "does not exist")
    assert stdout == ""  # refused before any fitting was printed


def test_output_under_a_file_is_refused(run_cli, files):
    out = files["still"] / "orientation.csv"
    code, _, err = run_cli("fuse", files["still"], "-o", out)
    _one_line_error(code, err, "is a file, not a folder")
    code, _, err = run_cli("record", "--source", "sim", "-t", "0.5", "-o", out)
    _one_line_error(code, err, "is a file, not a folder")


def test_calibration_file_that_is_a_folder(run_cli, files, tmp_path):
    code, _, err = run_cli(
        "apply", files["dir"] / "folder", files["still"], "-o", tmp_path / "o.csv"
    )
    _one_line_error(code, err, "is a folder")


def test_calibration_file_with_units_of_another_sensor(run_cli, files, tmp_path):
    code, _, err = run_cli("apply", files["gyr_as_acc"], files["still"], "-o", tmp_path / "o.csv")
    _one_line_error(code, err, "rad/s", "fit it again")


def test_calibration_file_with_an_unknown_sensor(run_cli, files, tmp_path):
    code, _, err = run_cli("apply", files["foo_sensor"], files["still"], "-o", tmp_path / "o.csv")
    _one_line_error(code, err, "'foo'", "acc, gyr, mag")


def test_mag_calibration_on_a_file_without_mag(run_cli, files, tmp_path):
    code, _, err = run_cli("apply", files["mag_cal"], files["nomag"], "-o", tmp_path / "o.csv")
    _one_line_error(code, err, "mag")
    code, _, err = run_cli("fuse", files["nomag"], "--cal", files["mag_cal"])
    _one_line_error(code, err, "mag")


def test_mag_fit_of_a_board_that_never_turned_says_so(run_cli, files, tmp_path):
    code, _, err = run_cli("calibrate", "mag", files["still"], "-o", tmp_path / "m.json")
    _one_line_error(code, err, "hardly turned")


def test_mag_fit_error_in_russian(run_cli, files, tmp_path):
    code, _, err = run_cli(
        "calibrate", "mag", files["still"], "-o", tmp_path / "m.json", env={"LANG": "ru_RU.UTF-8"}
    )
    _one_line_error(code, err, "почти не поворачивалась")


@pytest.mark.slow
def test_save_implies_plot_in_calibrate(run_cli, tmp_path):
    from imukit.sensors.presets import imu
    from imukit.sim import simulate, six_position

    rec, _ = simulate(six_position(dwell=3.0, transition=2.0), imu("course"), rng=1)
    f = rec.save(tmp_path / "six.csv")
    code, out, err = run_cli(
        "calibrate", "accel", f, "-o", tmp_path / "a.json", "--save", tmp_path / "a.png"
    )
    assert code == 0, err
    assert (tmp_path / "a.png").stat().st_size > 10_000


def test_record_refuses_a_zero_rate(run_cli, tmp_path):
    code, _, err = run_cli(
        "record", "--source", "sim", "--rate", "0", "-t", "1", "-o", tmp_path / "r.csv"
    )
    _one_line_error(code, err, "sample rate")
    assert not (tmp_path / "r.csv").exists()


@pytest.mark.parametrize("still", ["-1", "1000"])
def test_drift_refuses_a_still_start_outside_the_record(run_cli, files, still):
    code, _, err = run_cli("drift", files["still"], "--still", still)
    _one_line_error(code, err, "--still")


def test_altitude_refuses_a_zero_reference_pressure(run_cli, files):
    code, _, err = run_cli("altitude", files["still"], "--absolute", "--p0", "0")
    _one_line_error(code, err, "--p0")


def test_fuse_refuses_a_declination_beyond_180(run_cli, files):
    code, _, err = run_cli("fuse", files["still"], "--declination", "500")
    _one_line_error(code, err, "−180…180")


def test_help_shows_no_emoji_for_i2c_specs(run_cli):
    for cmd in (("record",), ("calibrate", "accel")):
        code, out, _ = run_cli(*cmd, "--help")
        assert code == 0
        assert "i2c:N:CHIP" in out and "\U0001f68c" not in out


def test_fuse_tells_to_calibrate_a_rejected_magnetometer(run_cli, tmp_path):
    from imukit.sensors.presets import imu
    from imukit.sim import simulate, tumble

    rec, _ = simulate(tumble(duration=20.0), imu("course"), rng=2)
    f = rec.save(tmp_path / "tumble.csv")
    code, out, err = run_cli("fuse", f, "--lang", "en")
    assert code == 0, err
    assert "calibrate mag" in err and "--cal mag.json" in err
    assert "madgwick()" not in out


def test_calibration_report_in_russian_uses_russian_units_and_method(run_cli, tmp_path):
    from imukit.sensors.presets import imu
    from imukit.sim import simulate, tumble

    rec, _ = simulate(tumble(duration=20.0), imu("course"), rng=2)
    f = rec.save(tmp_path / "tumble.csv")
    code, out, err = run_cli("calibrate", "mag", f, "-o", tmp_path / "m.json", "--lang", "ru")
    assert code == 0, err
    assert "мкТл" in out and "µT" not in out and "uT" not in out
    assert "эллипсоид" in out or "сфера" in out
    offset = next(line for line in out.splitlines() if line.startswith("смещение нуля Z"))
    assert re.search(r"\(мкТл\): \[[+−]\d+,\d{5}; [+−]\d+,\d{5}; [+−]\d+,\d{5}\]$", offset), offset
    norm = next(line for line in out.splitlines() if line.startswith("|m|"))
    assert re.search(r"\d\.\d", norm) is None and re.search(
        r"после: \d+,\d+ ± \d,\d+ мкТл", norm
    ), norm


def test_faces_held_too_briefly_say_how_long_in_russian(run_cli, tmp_path):
    # +z for 4 s, then +x for about 1 s only: +x is "too brief"
    t = np.arange(525) / 100.0
    acc = np.where((t < 4.0)[:, None], [0.0, 0.0, G], [G, 0.0, 0.0])
    acc[400:425] = [G / 2**0.5, 0.0, G / 2**0.5]
    rng = np.random.default_rng(1)
    rec = Recording(
        t, acc=acc + 0.005 * rng.standard_normal(acc.shape), meta={"sample_rate_hz": 100.0}
    )
    f = rec.save(tmp_path / "brief.csv")
    code, _, err = run_cli("calibrate", "accel", f, "-o", tmp_path / "a.json", "--lang", "ru")
    _one_line_error(code, err, "слишком коротко удерживались +x (")
    assert re.search(r"\+x \(\d,\d с\)", err), err
    code, _, err = run_cli("calibrate", "accel", f, "-o", tmp_path / "a.json", "--lang", "en")
    assert re.search(r"face\(s\) \+x \(\d\.\d s\) held too briefly", err), err


def test_lang_option_chooses_the_language_of_library_errors(run_cli, files, tmp_path):
    out = tmp_path / "m.json"
    code, _, err = run_cli("calibrate", "mag", files["still"], "-o", out, "--lang", "ru")
    _one_line_error(code, err, "почти не поворачивалась")
    code, _, err = run_cli(
        "calibrate", "mag", files["still"], "-o", out, "--lang", "en", env={"LANG": "ru_RU.UTF-8"}
    )
    _one_line_error(code, err, "hardly turned")


def test_error_after_a_progress_bar_is_still_one_line(run_cli, files):
    code, _, err = run_cli("allan", files["still"], "--kind", "foo")
    _one_line_error(code, err, "foo")


def test_common_analysis_and_device_errors_in_russian(run_cli, files, tmp_path):
    ru = {"LANG": "ru_RU.UTF-8"}
    code, _, err = run_cli("allan", files["still"], "--taus", "1000", env=ru)
    _one_line_error(code, err, "запишите дольше")
    code, _, err = run_cli("record", "--source", "bogus", "-o", tmp_path / "r.csv", env=ru)
    _one_line_error(code, err, "неизвестный источник")
    code, _, err = run_cli(
        "record", "--source", "i2c:7:mpu6050", "-o", tmp_path / "r.csv", "-t", "1", env=ru
    )
    _one_line_error(code, err, "шины I2C 7 нет")
    assert "none" not in err  # no English word in the Russian line
    code, _, err = run_cli("fuse", files["still"], "--filter", "kalman", env=ru)
    _one_line_error(code, err, "неизвестный фильтр")


def test_constant_signal_has_a_russian_message():
    from imukit.analysis.allan import allan_deviation
    from imukit.errors import ImukitError

    with pytest.raises(ImukitError) as exc:
        allan_deviation(np.ones(1000), 100.0)
    assert "значение постоянно" in exc.value.message("ru") and "constant" in str(exc.value)


def test_fit_warnings_are_printed_in_russian(run_cli, tmp_path):
    from imukit.sensors.presets import imu
    from imukit.sim import simulate, turntable

    rec, _ = simulate(turntable(angle_deg=90.0, rest=2.0), imu("course"), rng=4)
    f = rec.save(tmp_path / "turns.csv")
    code, _, err = run_cli("calibrate", "mag", f, "-o", tmp_path / "m.json", "--lang", "ru")
    assert code == 0, err
    warnings = [x for x in err.splitlines() if x.startswith("предупреждение: ")]
    assert warnings and not any("the " in w for w in warnings), err


def test_binary_file_to_allan_and_drift_is_one_clear_line(run_cli, tmp_path):
    f = tmp_path / "noise.csv"
    f.write_bytes(bytes(range(256)) * 8)
    for cmd in ("allan", "drift"):
        code, _, err = run_cli(cmd, f)
        _one_line_error(code, err, "binary data")


def test_plain_csv_without_a_known_sensor_column_names_the_ignored_ones(run_cli, tmp_path):
    f = tmp_path / "log.csv"
    f.write_text("t,foo,bar\n0,1,2\n0.01,1,2\n0.02,1,2\n")
    code, _, err = run_cli("allan", f)
    _one_line_error(code, err, "foo, bar", "acc_x_g")


def test_import_refuses_an_unknown_platform_before_reading(run_cli, tmp_path):
    f = tmp_path / "Gyroscope.csv"
    f.write_text("time,seconds_elapsed,z,y,x\n")
    code, _, err = run_cli("import", f, "-o", tmp_path / "p.csv", "--platform", "windows")
    _one_line_error(code, err, "android or ios")


def test_allan_report_in_russian_writes_units_in_russian(run_cli, files):
    code, out, err = run_cli("allan", files["still"], "--lang", "ru")
    assert code == 0, err
    assert "°/√ч" in out and "°/с/√Гц" in out and "перекрывающаяся" in out
    assert "√h" not in out and "Hz" not in out


def test_record_says_it_uses_the_simulator_in_the_asked_language(run_cli, tmp_path):
    code, _, err = run_cli("record", "-t", "0.5", "-o", tmp_path / "r.csv", "--lang", "ru")
    assert code == 0, err
    assert "датчик не найден" in err and "no sensor found" not in err


def test_allan_of_a_two_sample_record_says_too_short_not_constant(run_cli, tmp_path):
    rec = Recording(np.array([0.0, 0.01]), gyr=np.ones((2, 3)), meta={"sample_rate_hz": 100.0})
    f = rec.save(tmp_path / "two.csv")
    code, _, err = run_cli("allan", f)
    _one_line_error(code, err, "at least 4")
