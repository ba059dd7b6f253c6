"""Phone exports: small phyphox and Sensor Logger files written here, in the apps' layouts."""

from __future__ import annotations

import shutil
import zipfile
from pathlib import Path

import numpy as np
import pytest

from imukit.errors import DataFormatError
from imukit.importers import load_phone

N = 200


def _t(rate: float, n: int = N, t0: float = 0.0) -> np.ndarray:
    return t0 + np.arange(n) / rate


def _phyphox_csv(
    header: list[str], cols: list[np.ndarray], delim: str = ",", decimal_comma: bool = False
) -> str:
    lines = [delim.join(f'"{h}"' for h in header)]
    for row in np.column_stack(cols):
        cells = [f"{v:.9E}" for v in row]
        if decimal_comma:
            cells = [c.replace(".", ",") for c in cells]
        lines.append(delim.join(cells))
    return "\n".join(lines) + "\n"


def test_phyphox_single_csv_of_the_accelerometer(tmp_path):
    t = _t(100.0)
    acc = np.column_stack([0.1 + 0 * t, -0.2 + 0 * t, 9.81 + 0.01 * np.sin(t)])
    text = _phyphox_csv(
        [
            "Time (s)",
            "Acceleration x (m/s^2)",
            "Acceleration y (m/s^2)",
            "Acceleration z (m/s^2)",
            "Absolute acceleration (m/s^2)",
        ],
        [t, acc[:, 0], acc[:, 1], acc[:, 2], np.linalg.norm(acc, axis=1)],
    )
    path = tmp_path / "Raw Data.csv"
    path.write_text(text)
    rec = load_phone(path)
    assert rec.channels == ["acc"] and len(rec) == N
    np.testing.assert_allclose(rec.acc, acc, rtol=1e-8)
    assert rec.meta["app"] == "phyphox" and rec.sample_rate == pytest.approx(100.0)


def test_phyphox_zip_merges_sensors_onto_the_accelerometer_time(tmp_path):
    ta, tg, tm, tp = _t(200.0, 400), _t(100.0, 200, 0.003), _t(50.0, 100, 0.01), _t(10.0, 20, 0.02)
    gyr = np.column_stack(
        [0.1 * tg, 0 * tg, -0.05 + 0 * tg]
    )  # ramps: linear interpolation is exact
    files = {
        "Accelerometer.csv": _phyphox_csv(
            ["Time (s)"] + [f"Acceleration {a} (m/s^2)" for a in "xyz"],
            [ta, 0 * ta, 0 * ta, 9.8 + 0 * ta],
            ";",
            True,
        ),
        "Gyroscope.csv": _phyphox_csv(
            ["Time (s)"] + [f"Gyroscope {a} (rad/s)" for a in "xyz"], [tg, *gyr.T], ";", True
        ),
        "Magnetometer.csv": _phyphox_csv(
            ["Time (s)"] + [f"Magnetic field {a} (µT)" for a in "xyz"],
            [tm, 20 + 0 * tm, 0 * tm, -40 + 0 * tm],
            ";",
            True,
        ),
        "Pressure.csv": _phyphox_csv(
            ["Time (s)", "Pressure (hPa)"], [tp, 1013.25 + 0 * tp], ";", True
        ),
        "meta/device.csv": '"property";"value"\n"deviceModel";"test"\n',
    }
    path = tmp_path / "export.zip"
    with zipfile.ZipFile(path, "w") as z:
        for name, text in files.items():
            z.writestr(name, text)
    rec = load_phone(path)
    assert rec.channels == ["acc", "gyr", "mag", "pressure"]
    assert rec.meta["time_base"] == "acc" and set(rec.meta["resampled"]) == {
        "gyr",
        "mag",
        "pressure",
    }
    # the overlap: from the latest start (0.02 s) to the earliest end (1.92 s, pressure)
    assert rec.meta["t0_s"] == pytest.approx(0.02) and rec.t[-1] + 0.02 == pytest.approx(1.92)
    np.testing.assert_allclose(rec.pressure, 101325.0)
    np.testing.assert_allclose(rec.mag[:, 2], -40.0)
    np.testing.assert_allclose(rec.gyr[:, 0], 0.1 * (rec.t + rec.meta["t0_s"]), atol=1e-9)


@pytest.mark.parametrize("gyr_t0, says", [
    (0.003, ("gyr interpolated onto the acc time stamps", "gyr интерполированы на отметки времени acc")),
    (0.0, ("all on the acc time stamps", "все на отметках времени acc")),
])  # fmt: skip
def test_info_and_import_say_which_sensors_were_interpolated(tmp_path, run_cli, gyr_t0, says):
    # info showed a phone export's statistics, the gyro interpolated onto the accelerometer's
    # stamps, without a word; and a gyro on the same stamps (exact) was listed as resampled
    ta, tg = _t(100.0), _t(100.0, N, gyr_t0)
    path = tmp_path / "export.zip"
    with zipfile.ZipFile(path, "w") as z:
        z.writestr(
            "Accelerometer.csv",
            _phyphox_csv(
                ["Time (s)"] + [f"Acceleration {a} (m/s^2)" for a in "xyz"],
                [ta, 0 * ta, 0 * ta, 9.8 + 0 * ta],
            ),
        )
        z.writestr(
            "Gyroscope.csv",
            _phyphox_csv(
                ["Time (s)"] + [f"Gyroscope {a} (rad/s)" for a in "xyz"],
                [tg, 0 * tg, 0.1 + 0 * tg, 0 * tg],
            ),
        )
    assert load_phone(path).meta["resampled"] == (["gyr"] if gyr_t0 else [])
    for lang, said in zip(("en", "ru"), says, strict=True):
        code, out, _ = run_cli("info", path, "--lang", lang)
        assert code == 0 and said in " ".join(out.split()), out
        code, out, _ = run_cli("import", path, "-o", tmp_path / "x.csv", "--lang", lang)
        assert code == 0 and said in " ".join(out.split()), out


def test_phyphox_linear_acceleration_only_is_refused(tmp_path):
    t = _t(100.0)
    text = _phyphox_csv(
        ["Time (s)"] + [f"Linear Acceleration {a} (m/s^2)" for a in "xyz"], [t, 0 * t, 0 * t, 0 * t]
    )
    path = tmp_path / "linear.csv"
    path.write_text(text)
    with pytest.raises(DataFormatError, match="with g"):
        load_phone(path)


def _sl_csv(t: np.ndarray, cols: dict[str, np.ndarray]) -> str:
    names = ["time", "seconds_elapsed", *cols]
    rows = [",".join(names)]
    for i, ti in enumerate(t):
        rows.append(
            ",".join(
                [str(int(1.7e18 + ti * 1e9)), f"{ti:.6f}"] + [f"{cols[c][i]:.6f}" for c in cols]
            )
        )
    return "\n".join(rows) + "\n"


def _zip(path, files: dict[str, str]):
    with zipfile.ZipFile(path, "w") as z:
        for name, text in files.items():
            z.writestr(name, text)
    return path


def test_sensor_logger_android_zip(tmp_path):
    t = _t(100.0)
    files = {
        # Sensor Logger writes z, y, x in that order
        "TotalAcceleration.csv": _sl_csv(
            t, {"z": 9.8 + 0 * t, "y": 0.2 + 0 * t, "x": -0.1 + 0 * t}
        ),
        "Gyroscope.csv": _sl_csv(t, {"z": 0.01 + 0 * t, "y": 0 * t, "x": 0 * t}),
        "Magnetometer.csv": _sl_csv(t, {"z": -40 + 0 * t, "y": 5 + 0 * t, "x": 20 + 0 * t}),
        "Barometer.csv": _sl_csv(
            t[::10], {"relativeAltitude": 0 * t[::10], "pressure": 1000.0 + 0 * t[::10]}
        ),
        "Metadata.csv": "device name,platform\ntest,android\n",
    }
    rec = load_phone(_zip(tmp_path / "sl.zip", files))
    assert rec.channels == ["acc", "gyr", "mag", "pressure"]
    np.testing.assert_allclose(rec.acc[0], [-0.1, 0.2, 9.8])
    np.testing.assert_allclose(rec.mag[0], [20, 5, -40])
    np.testing.assert_allclose(rec.pressure, 100000.0)  # mbar -> Pa
    assert rec.meta["app"] == "Sensor Logger" and rec.meta["platform"] == "android"


def test_sensor_logger_ios_rebuilds_specific_force_with_the_right_sign(tmp_path):
    t = _t(100.0)
    # iOS, flat on a table: gravity reads -z (in m/s² with "Standardise Units" semantics), user acceleration ~0
    files = {
        "Accelerometer.csv": _sl_csv(t, {"z": 0.05 + 0 * t, "y": 0 * t, "x": 0 * t}),
        "Gravity.csv": _sl_csv(t, {"z": -9.8 + 0 * t, "y": 0 * t, "x": 0 * t}),
        "Metadata.csv": "device name,platform\niPhone,iOS\n",
    }
    rec = load_phone(_zip(tmp_path / "ios.zip", files))
    np.testing.assert_allclose(rec.acc[:, 2], 9.75)  # specific force: z up reads +g
    assert rec.meta["platform"] == "ios"
    files.pop("Metadata.csv")
    with pytest.raises(DataFormatError, match="--platform"):
        load_phone(_zip(tmp_path / "ios2.zip", files))
    assert load_phone(tmp_path / "ios2.zip", platform="ios").acc[0, 2] == pytest.approx(9.75)


def test_sensor_logger_gravity_free_accelerometer_alone_is_refused(tmp_path):
    t = _t(100.0)
    path = tmp_path / "Accelerometer.csv"
    path.write_text(_sl_csv(t, {"z": 0 * t, "y": 0 * t, "x": 0 * t}))
    with pytest.raises(DataFormatError, match="gravity removed"):
        load_phone(path)


def test_sensor_logger_csv_needs_its_original_name(tmp_path):
    t = _t(100.0)
    path = tmp_path / "renamed.csv"
    path.write_text(_sl_csv(t, {"z": 0 * t, "y": 0 * t, "x": 0 * t}))
    with pytest.raises(DataFormatError, match="file name"):
        load_phone(path)


def test_repeated_time_stamps_are_dropped(tmp_path):
    t = np.repeat(_t(50.0, 100), 2)  # every stamp twice
    path = tmp_path / "Gyroscope.csv"
    path.write_text(_sl_csv(t, {"z": 0 * t, "y": 0 * t, "x": 0.5 + 0 * t}))
    rec = load_phone(path)
    assert len(rec) == 100 and np.all(np.diff(rec.t) > 0)


def test_unknown_files_are_refused_with_a_hint(tmp_path):
    path = tmp_path / "other.csv"
    path.write_text("a,b\n1,2\n")
    with pytest.raises(DataFormatError, match="neither a phyphox nor a Sensor Logger"):
        load_phone(path)
    bad = tmp_path / "broken.zip"
    bad.write_bytes(b"PK\x03\x04 not really")
    with pytest.raises(DataFormatError, match="zip"):
        load_phone(bad)


def _phyphox_sensor_file(unit: str, t: np.ndarray, v: np.ndarray, delim=";", comma=False) -> str:
    # the layout of phyphox's per-sensor export files (seen in a real iPhone export):
    # "Time (s)";"X (m/s^2)";"Y (m/s^2)";"Z (m/s^2)" and numbers like 1.420416665E-3
    head = delim.join(f'"{h}"' for h in ["Time (s)"] + [f"{a} ({unit})" for a in "XYZ"])
    rows = []
    for ti, vi in zip(t, v, strict=True):
        cells = [f"{x:.9E}" for x in (ti, *vi)]
        rows.append(delim.join(c.replace(".", ",") if comma else c for c in cells))
    return "\n".join([head, *rows]) + "\n"


@pytest.mark.parametrize("delim, comma", [(";", False), ("\t", True), (",", False)])
def test_phyphox_per_sensor_files_take_the_sensor_from_the_file_name(tmp_path, delim, comma):
    t = _t(100.0)
    acc = np.column_stack([0 * t + 0.3, 0 * t - 0.2, 0 * t + 9.79])
    gyr = np.column_stack([0 * t + 0.01, 0 * t, 0 * t - 0.02])
    mag = np.column_stack([0 * t + 20.0, 0 * t - 5.0, 0 * t - 42.0])
    folder = tmp_path / "phyphox"
    folder.mkdir()
    (folder / "Accelerometer.csv").write_text(_phyphox_sensor_file("m/s^2", t, acc, delim, comma))
    (folder / "Linear Accelerometer.csv").write_text(
        _phyphox_sensor_file("m/s^2", t, acc * 0, delim, comma)
    )
    (folder / "Gyroscope.csv").write_text(_phyphox_sensor_file("rad/s", t, gyr, delim, comma))
    (folder / "Magnetometer.csv").write_text(_phyphox_sensor_file("µT", t, mag, delim, comma))
    (folder / "meta").mkdir()
    (folder / "meta" / "device.csv").write_text(
        '"property";"value"\n"deviceModel";"iPhone13,4"\n"deviceBrand";"Apple"\n'
    )
    rec = load_phone(folder)
    assert rec.channels == ["acc", "gyr", "mag"] and rec.meta["platform"] == "ios"
    np.testing.assert_allclose(rec.acc, acc, rtol=1e-8)  # phyphox gives specific force on iOS too
    np.testing.assert_allclose(rec.gyr, gyr, rtol=1e-8)
    np.testing.assert_allclose(rec.mag, mag, rtol=1e-8)
    notes = " ".join(n["en"] for n in rec.meta["notes"])
    assert "Linear Accelerometer.csv: linear acceleration (gravity removed)" in notes


def test_a_renamed_phyphox_file_is_told_apart_by_its_physics(tmp_path):
    t = _t(100.0)
    with_g = np.column_stack([0 * t, 0 * t, 0 * t + 9.8])
    path = tmp_path / "Unbenannt.csv"
    path.write_text(_phyphox_sensor_file("m/s^2", t, with_g))
    assert load_phone(path).channels == ["acc"]
    path.write_text(_phyphox_sensor_file("m/s^2", t, with_g * 0.01))
    with pytest.raises(DataFormatError, match="with g"):
        load_phone(path)


def test_xio_style_headers_import_every_sensor_and_name_the_columns_left_out(tmp_path):
    # x-io's NGIMU/x-IMU3 software and many loggers write "Accelerometer X (g)", "Magnetometer X (uT)":
    # all three triads are kept (once only the gyroscope was, silently), and a column not used is named.
    t = _t(100.0)
    gyr = np.column_stack([0.5 + 0 * t, -1.0 + 0 * t, 2.0 * np.sin(t)])
    acc = np.column_stack([0.01 + 0 * t, -0.02 + 0 * t, 0.99 + 0 * t])
    mag = np.column_stack([15.0 + 0 * t, 0.4 + 0 * t, -41.0 + 0 * t])
    header = ["Time (s)"] + [f"Gyroscope {a} (deg/s)" for a in "XYZ"] + ["Temperature (degC)"]
    header += [f"Accelerometer {a} (g)" for a in "XYZ"] + [f"Magnetometer {a} (uT)" for a in "XYZ"]
    cols = [t, *gyr.T, 25.0 + 0 * t, *acc.T, *mag.T]
    path = tmp_path / "sensor_data.csv"
    path.write_text(_phyphox_csv(header, cols))
    rec = load_phone(path)
    assert sorted(rec.channels) == ["acc", "gyr", "mag"] and len(rec) == N
    np.testing.assert_allclose(rec.gyr, np.radians(gyr), rtol=1e-8)
    np.testing.assert_allclose(rec.acc, acc * 9.80665, rtol=1e-8)
    np.testing.assert_allclose(rec.mag, mag, rtol=1e-8)  # µT is imukit's unit
    notes = " ".join(n["en"] for n in rec.meta["notes"])
    # the temperature is the same file's, on the same stamps: kept as recorded, and said
    assert list(rec.extra) == ["Temperature (degC)"]
    np.testing.assert_array_equal(rec.extra["Temperature (degC)"], 25.0 + 0 * t)
    assert "columns kept as they are, not used: Temperature (degC)" in notes


def test_phone_columns_not_used_are_kept_on_the_base_stamps_and_named_on_other_stamps(tmp_path):
    # nothing recorded is lost, nothing is invented: the base file's own columns are kept row for
    # row (a NaN row and a disordered stamp included), a file on the very same stamps is kept too,
    # one on other stamps is left out and named (never interpolated), a text column is named
    ta = _t(100.0)
    batt = np.round(3.7 + 0.001 * np.arange(N), 3)  # exact in the file's 10 digits
    acc = np.column_stack([0 * ta, 0 * ta, 9.8 + 0.001 * np.arange(N)])
    acc[10] = np.nan  # an incomplete row: left out with its battery value
    tg = _t(50.0, 100, 0.005)
    files = {
        "Accelerometer.csv": _phyphox_csv(
            ["Time (s)"] + [f"Acceleration {a} (m/s^2)" for a in "xyz"] + ["Battery (V)"],
            [ta, *acc.T, batt],
        ),
        "Gyroscope.csv": _phyphox_csv(
            ["Time (s)"] + [f"Gyroscope {a} (rad/s)" for a in "xyz"] + ["Gyro temp (degC)"],
            [tg, 0 * tg, 0 * tg, 0 * tg, 30 + 0 * tg],
        ),
        "Magnetometer.csv": _phyphox_csv(
            ["Time (s)"] + [f"Magnetic field {a} (µT)" for a in "xyz"] + ["Accuracy"],
            [ta, 20 + 0 * ta, 0 * ta, -40 + 0 * ta, 3 + 0 * ta],
        ),
    }
    lines = files["Accelerometer.csv"].splitlines()
    lines[0] += ',"Label"'
    lines[1:] = [ln + (',"walk"' if i == 3 else ",1") for i, ln in enumerate(lines[1:])]
    files["Accelerometer.csv"] = "\n".join(lines) + "\n"
    rec = load_phone(_zip(tmp_path / "export.zip", files))
    assert rec.meta["time_base"] == "acc"
    rows = np.searchsorted(ta, (rec.t + rec.meta["t0_s"]).round(9))  # the base rows kept
    assert 10 not in rows and len(rows) == 197  # the NaN row left out, and the rows outside
    # the gyroscope's span
    assert list(rec.extra) == ["Battery (V)", "Magnetometer.csv Accuracy"]
    np.testing.assert_array_equal(rec.extra["Battery (V)"], batt[rows])
    np.testing.assert_array_equal(rec.extra["Magnetometer.csv Accuracy"], 3.0)
    notes = [n["en"] for n in rec.meta["notes"]]
    left = next(n for n in notes if n.startswith("not kept"))
    assert "Gyroscope.csv Gyro temp (degC)" in left and "interpolate" in left
    assert "Accelerometer.csv: Label" in left and "not numbers on every line" in left
    ru = next(n["ru"] for n in rec.meta["notes"] if n["en"].startswith("not kept"))
    assert "Gyro temp (degC)" in ru and "не интерполирует" in ru


def test_a_folder_is_read_two_levels_deep_only(tmp_path):
    # "imukit info /tmp" read a phone export found anywhere below (and failed on a broken one
    # from another program); an export unpacked into a folder of its own is still found
    from imukit.errors import DataFormatError
    from imukit.io.reader import load

    src = Path(__file__).parent / "data" / "phones" / "samsung_a520f_sensorlogger"
    one_down = tmp_path / "a" / "export"
    shutil.copytree(src, one_down)
    assert load(tmp_path / "a").meta["source"].startswith("phone:")
    deep = tmp_path / "b" / "x" / "y" / "export"
    shutil.copytree(src, deep)
    with pytest.raises(DataFormatError, match="one folder down"):
        load(tmp_path / "b")


def test_a_single_phone_file_is_named_once_in_its_notes(run_cli):
    # "Magnetometer.csv: Magnetometer.csv: the magnetic field's median size ...": the note names
    # the file it is about (needed in a folder's export), and the command prefixed the same name
    path = (
        Path(__file__).parent
        / "data"
        / "phones"
        / "samsung_a520f_sensorlogger"
        / "Magnetometer.csv"
    )
    for lang in ("en", "ru"):
        code, _, err = run_cli("info", path, "--lang", lang)
        assert code == 0 and "Magnetometer.csv: Magnetometer.csv" not in err, err
        assert err.startswith("Magnetometer.csv: ") and ("µT" in err or "мкТл" in err), err
    code, _, err = run_cli("info", path.parent)
    assert "samsung_a520f_sensorlogger: Magnetometer.csv: 13.0 µT, not the Earth" in err, err


def test_a_folder_of_a_makers_recordings_is_not_called_an_export_without_sensors(tmp_path, run_cli):
    # "no accelerometer, gyroscope, ... data in arduino.csv, bom.csv (Gravity.csv is the phone's
    # estimate ...)": both files hold an accelerometer and a gyro, read one by one
    rows = "".join(f"{k / 100:.2f},0.01,-0.02,1.0,0.5,0.1,-0.2\n" for k in range(100))
    (tmp_path / "logs").mkdir()
    (tmp_path / "logs" / "arduino.csv").write_text(
        "t_s,ax_g,ay_g,az_g,gx_dps,gy_dps,gz_dps\n" + rows
    )
    (tmp_path / "logs" / "bom.csv").write_bytes(
        b"\xef\xbb\xbfTime (s),AccX (g),AccY (g),AccZ (g),GyrX (deg/s),GyrY (deg/s),GyrZ (deg/s)\n"
        + rows.encode()
    )
    for lang, words in (
        ("en", "a folder of CSV files (arduino.csv, bom.csv), not a phone export"),
        ("ru", "папка с CSV-файлами (arduino.csv, bom.csv), а не экспорт"),
    ):
        code, _, err = run_cli("info", tmp_path / "logs", "--lang", lang)
        assert code == 1 and words in err and "Gravity" not in err, err
        assert str(tmp_path / "logs" / "arduino.csv") in err and err.strip().count("\n") == 0
    for name in ("arduino.csv", "bom.csv"):
        assert run_cli("info", tmp_path / "logs" / name)[0] == 0


def test_phyphox_keeps_the_clock_time_of_its_start(tmp_path):
    # meta/time.csv as phyphox writes it: the system time (Unix s) at each START and PAUSE;
    # t = 0 is the first sample every sensor has (experiment time 0.02 s here)
    ta, tg = _t(100.0, 300), _t(100.0, 300, 0.02)
    files = {
        "Accelerometer.csv": _phyphox_csv(
            ["Time (s)"] + [f"Acceleration {a} (m/s^2)" for a in "xyz"],
            [ta, 0 * ta, 0 * ta, 9.8 + 0 * ta],
        ),
        "Gyroscope.csv": _phyphox_csv(
            ["Time (s)"] + [f"Gyroscope {a} (rad/s)" for a in "xyz"], [tg, 0 * tg, 0 * tg, 0 * tg]
        ),
        "meta/time.csv": '"event","experiment time","system time","system time text"\n'
        '"START",0.000000000E0,1759652400.000,"2025-10-05 10:20:00.000 UTC+02:00"\n'
        '"PAUSE",1.330727321E0,1759652401.331,"2025-10-05 10:20:01.331 UTC+02:00"\n'
        '"START",1.330727321E0,1759652405.512,"2025-10-05 10:20:05.512 UTC+02:00"\n',
    }
    folder = tmp_path / "export"
    for name, text in files.items():
        (folder / name).parent.mkdir(parents=True, exist_ok=True)
        (folder / name).write_text(text)
    rec = load_phone(folder)
    assert rec.meta["t0_s"] == pytest.approx(0.02)
    assert rec.meta["time_origin_s"] == pytest.approx(1759652400.02)
    assert rec.meta["start_utc"] == "2025-10-05T08:20:00.020Z"
    (folder / "meta" / "time.csv").unlink()  # no time reference: nothing made up
    assert "time_origin_s" not in load_phone(folder).meta
