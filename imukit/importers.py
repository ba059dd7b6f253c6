"""Phone exports into a Recording: phyphox and Sensor Logger, a zip, a folder or one CSV, in SI.

Each CSV is read by the input layer (imukit/io/table.py: the recordings' dialects); this
module knows what the apps' files mean. imukit.io.reader.load sends phone exports here.

- **phyphox** ("Export data" as CSV: comma, tab or semicolon; decimal point or comma; one
  file per sensor in a zip or folder, or one CSV). Two header styles: the experiment's
  ``"Time (s)","Acceleration x (m/s^2)",...`` (``Gyroscope x (rad/s)``, ``Magnetic field x
  (µT)``, ``Pressure (hPa)``), and per-sensor files ``Accelerometer.csv``, ``Gyroscope.csv``,
  ``Magnetometer.csv`` with ``"Time (s)","X (m/s^2)",...``, where the file name says which
  sensor. phyphox gives acceleration as specific force in m/s² on iOS and Android alike
  (screen up reads z = +g). "Linear Acceleration" (gravity removed) is not what an
  accelerometer measures and is left out. ``meta/device.csv`` names the phone.
- **Sensor Logger** (zip, folder or one of its CSVs under its original name): ``time`` (ns
  since the epoch), ``seconds_elapsed``, ``x``, ``y``, ``z`` in m/s², rad/s, µT, pressure in
  mbar (the app's UNITS.md). ``TotalAcceleration.csv`` has gravity (Android);
  ``Accelerometer.csv`` has it removed, ``Gravity.csv`` holds it. iOS reports acceleration
  and gravity with the opposite sign to Android and its uncalibrated accelerometer in g,
  unless the recording was made with "Standardise Units & Frames" (``standardisation`` true
  in ``Metadata.csv``: already in Android's convention). The platform is the metadata's
  ``platform`` field. Renamed headers are read when the axes are still recognisable
  (``X``, ``acc_x``, ``x (m/s^2)``).

The sensors run at different rates: the channels are interpolated onto one sensor's time
stamps (the accelerometer's, else the fastest triad's) where all of them have data. A gap in
any sensor (longer than a few of its sample periods) stays a gap: no sample is invented across
it. The columns no channel uses are kept in ``Recording.extra`` as recorded when they are on
the base's own stamps, else left out and named (``_kept``). Every choice (a sensor left out
and why, repaired stamps, gaps, columns kept or not) is a note in
``meta["notes"]`` (English and Russian).
"""

from __future__ import annotations

import dataclasses
import os
import re
import zipfile
import zlib
from pathlib import Path

import numpy as np

from imukit.errors import DataFormatError
from imukit.i18n import Text
from imukit.io import timebase
from imukit.io.columns import grouped, unit_key
from imukit.io.dialect import HEAD_BYTES, cut_note, decode_head
from imukit.io.gz import CUT_NOTE, GzipStream
from imukit.io.table import read_table, text_rows
from imukit.recording import ALL_COLUMNS, Recording
from imukit.units import G0, quantity, to_si


class NoInertialData(DataFormatError):
    """An export (or one CSV taken for a phone app's) with no sensor data imukit reads and no
    file that names what it holds instead: for one CSV, the plain reader's refusal says more."""


# Sensor Logger file stems (lower case, no spaces/underscores) -> role
SENSOR_LOGGER_FILES = {
    "totalacceleration": "total",
    "accelerometer": "linear",
    "gravity": "gravity",
    "gyroscope": "gyr",
    "magnetometer": "mag",
    "barometer": "baro",
    "accelerometeruncalibrated": "acc_uncal",
    "gyroscopeuncalibrated": "gyr_uncal",
    "magnetometeruncalibrated": "mag_uncal",
}
# files that hold no inertial data, for the refusal of a non-inertial export
_OTHER_FILES = {
    "location": ("location", "местоположения"),
    "orientation": ("orientation (the phone's own fusion)", "ориентации (расчёт самого телефона)"),
    "compass": ("compass", "компаса"),
    "battery": ("battery", "батареи"),
    "light": ("light", "освещённости"),
    "microphone": ("microphone", "микрофона"),
    "pedometer": ("pedometer", "шагомера"),
    "heartrate": ("heart rate", "пульса"),
    "annotation": ("annotation", "пометок"),
    "proximity": ("proximity", "датчика приближения"),
}
# phyphox per-sensor file stems -> channel
_PHYPHOX_FILES = {
    "accelerometer": "acc",
    "acceleration": "acc",
    "linear accelerometer": "linacc",
    "linear acceleration": "linacc",
    "gyroscope": "gyr",
    "magnetometer": "mag",
    "magnetic field": "mag",
    "pressure": "pressure",
    "barometer": "pressure",
}
_PHYPHOX_COLUMN = re.compile(
    r"^(?:(linear acceleration|acceleration|accelerometer|gyroscope|magnetic field|magnetometer) )?"
    r"([xyz]) \((.+)\)$"
)
_ROLE_NAMES = {
    "acc": ("accelerometer", "акселерометр"),
    "gyr": ("gyroscope", "гироскоп"),
    "mag": ("magnetometer", "магнитометр"),
    "pressure": ("barometer", "барометр"),
}


def load_phone(
    path: str | os.PathLike,
    platform: str | None = None,
    uncalibrated: bool = False,
    skip_bad_lines: bool = False,
) -> Recording:
    """Read a phyphox or Sensor Logger export (a ``.zip``, a folder, or one ``.csv``) in SI.

    ``platform`` ("android" | "ios") is needed only for Sensor Logger acceleration rebuilt
    from Accelerometer.csv + Gravity.csv when no Metadata.csv names the platform.
    ``uncalibrated``: use Sensor Logger's *Uncalibrated files (raw: what a calibration needs).
    ``skip_bad_lines``: leave out lines with text in a number column (counted in a note).
    """
    path = Path(path)
    if platform is not None and platform.lower() not in ("android", "ios"):
        raise DataFormatError(
            f"--platform {platform!r}: use android or ios",
            ru=f"--platform {platform!r}: используйте android или ios",
        )
    if not path.exists():
        raise DataFormatError(
            "no such file or folder; check the path",
            path=path,
            ru="нет такого файла или папки; проверьте путь",
        )
    cut: list[str] = []
    files = _read_files(path, cut)
    if not files:
        raise DataFormatError(
            Text(
                "{what} no CSV files; give one recording file, or a phone app's CSV export "
                "(phyphox, Sensor Logger: its zip or folder)",
                "{what} нет CSV-файлов; укажите один файл записи или CSV-экспорт приложения "
                "на телефоне (phyphox, Sensor Logger: его zip или папку)",
                what=Text(
                    "this is a folder with (in it or one folder down)",
                    "это папка, в ней (или в папке на уровень ниже)",
                )
                if path.is_dir()
                else Text("the zip holds", "в zip-файле"),
            ),
            path=path,
        )
    if any(_is_phyphox(raw) for raw in files.values()):
        rec = _phyphox(files, path, skip_bad_lines)
    elif any(_is_sensor_logger(name, raw) for name, raw in files.items()):
        rec = _sensor_logger(files, path, platform, uncalibrated, skip_bad_lines)
    else:
        name, raw = next(iter(files.items()))
        first = _head(raw)[:60]
        raise DataFormatError(
            f"neither a phyphox nor a Sensor Logger export ({name}, first line {first!r}); export CSV from "
            "the app, or read the file as a plain CSV recording (`imukit info FILE`)",
            path=path,
            ru=f"это не экспорт phyphox и не Sensor Logger ({name}, первая строка {first!r}); экспортируйте "
            "CSV из приложения или читайте файл как обычную CSV-запись (`imukit info ФАЙЛ`)",
        )
    if cut:
        rec.meta["gzip_cut"] = cut
        rec.meta["notes"].append((Text("{f}: ", None, f=", ".join(cut)) + CUT_NOTE).to_dict())
    rec.meta["path"] = str(path)
    return rec.validate()


# --- reading the files ----------------------------------------------------------------------


_TEXT = (".csv", ".tsv", ".txt")
_GZ_LIMIT = 1 << 30  # bytes a gzipped file may unpack to (a phone's hour at 100 Hz is ~30 MB)


def _gunzipped(path: Path, cut: list[str]) -> bytes:
    """A ``.csv.gz`` file's text, unpacked; a stream cut while it was written is read up to the
    cut (its name added to ``cut``: a phone app killed while it gzipped); corrupt or oversized
    data is one clear refusal."""
    try:
        with open(path, "rb") as raw:
            gz = GzipStream(raw)
            data = gz.read(_GZ_LIMIT + 1)
    except (zlib.error, OSError) as exc:
        raise DataFormatError(
            f"the gzip data is broken ({exc}); export it again or re-download",
            path=path,
            ru=f"данные gzip повреждены ({exc}); экспортируйте или скачайте файл заново",
        ) from None
    if len(data) > _GZ_LIMIT:
        raise DataFormatError(
            "unpacks to more than 1 GB; gunzip it and split it, or export a shorter recording",
            path=path,
            ru="распаковывается больше чем в 1 ГБ; распакуйте и разделите его или экспортируйте запись короче",
        )
    if gz.truncated:
        cut.append(path.name)
    return data


def _is_gz_text(name: str) -> bool:
    return name.lower().endswith(tuple(e + ".gz" for e in _TEXT))


def _read_files(path: Path, cut: list[str]) -> dict[str, bytes]:
    """{relative name: bytes} of every CSV in a zip, a folder, or the one file; a gzipped CSV
    (``Gyroscope.csv.gz``) is unpacked and named as gunzip would name it (``cut``: see
    :func:`_gunzipped`). In a folder only its
    own files and those one folder down count (an export unpacked into a folder of its own):
    ``imukit info /tmp`` must not read whatever lies deep below."""
    if path.is_dir():
        files = {}
        near = [*path.glob("*"), *path.glob("*/*")]
        for p in sorted(near):
            if not p.is_file() or "__MACOSX" in p.parts:
                continue
            rel = p.relative_to(path).as_posix()
            if p.suffix.lower() in _TEXT:
                files[rel] = p.read_bytes()
            elif _is_gz_text(p.name) and rel[:-3] not in files:
                files[rel[:-3]] = _gunzipped(p, cut)
        return files
    if path.suffix.lower() == ".zip":
        try:
            with zipfile.ZipFile(path) as z:
                return {
                    n: z.read(n)
                    for n in z.namelist()
                    if n.lower().endswith((".csv", ".tsv", ".txt")) and "__MACOSX" not in n
                }
        except (zipfile.BadZipFile, EOFError, OSError, zlib.error):
            raise DataFormatError(
                "not a readable zip file (truncated download?)",
                path=path,
                ru="zip-файл не читается (недокачан?)",
            ) from None
    if path.suffix.lower() in _TEXT:
        return {path.name: path.read_bytes()}
    if _is_gz_text(path.name):
        return {path.name[:-3]: _gunzipped(path, cut)}
    raise DataFormatError(
        "a phone export is a .zip, a folder or a .csv (.csv.gz); export CSV from the app (not Excel .xls)",
        path=path,
        ru="экспорт с телефона — это .zip, папка или .csv (.csv.gz); экспортируйте из приложения CSV (не Excel .xls)",
    )


def _head(raw: bytes) -> str:
    """The first non-empty line of a file (any encoding the input layer reads), or ''."""
    try:
        text = decode_head(raw[:HEAD_BYTES], None)[0]
    except DataFormatError:
        return ""  # binary: no phone app's CSV
    return next((ln.strip() for ln in text.split("\n") if ln.strip()), "")


def _stem(name: str) -> str:
    return Path(name).stem.lower().strip()


def _where(path: Path, name: str) -> Path:
    """The file a refusal names: the CSV itself, or the export and the file inside it."""
    return path if path.is_file() and path.suffix.lower() != ".zip" else path / name


def _table(
    raw: bytes, name: str, path: Path, skip_bad: bool, notes: list[Text]
) -> tuple[list[str], np.ndarray, set[int]]:
    """Header cells, an (n, ncol) float array (NaN: empty cell) and the columns that are not a
    number on every line, read by the input layer (imukit/io/table.py: the recordings'
    dialects); lines left out are said in ``notes``."""
    tb = read_table(raw, _where(path, name), must_be_number=_numeric_column, skip_bad=skip_bad)
    if tb.skipped:
        shown = ", ".join(map(str, tb.skipped[:10])) + (", …" if len(tb.skipped) > 10 else "")
        notes.append(
            Text(
                "{f}: {n} unreadable line(s) skipped (--skip-bad-lines): {lines}",
                "{f}: пропущено нечитаемых строк: {n} (--skip-bad-lines): {lines}",
                f=name,
                n=len(tb.skipped),
                lines=shown,
            )
        )
    if tb.cut:
        notes.append(Text("{f}: ", None, f=name) + cut_note(*tb.cut))
    return tb.names, tb.data, tb.not_numbers


def _numeric_column(h: str) -> bool:
    """Columns that must hold numbers (text columns of other apps are left alone)."""
    low = h.lower()
    return bool(_axis(low) or _time_kind(low))


def _axis(h: str) -> str | None:
    """x, y or z for an axis column under any common naming: x, X, acc_x, "x (m/s^2)", X-axis."""
    h = re.sub(r"\s*[\(\[].*?[\)\]]\s*", "", h.lower()).strip()  # units in brackets
    h = re.sub(r"[-_ ]?axis$", "", h)
    m = re.fullmatch(r"(?:[a-z]+[ _.-]?)?([xyz])", h)
    return m.group(1) if m else None


def _time_kind(h: str) -> str | None:
    """'elapsed' (seconds from the start), 'epoch_ns' (Sensor Logger's time) or None."""
    h = re.sub(r"\s*[\(\[].*?[\)\]]\s*", "", h.lower()).strip().replace(" ", "_")
    if h in ("seconds_elapsed", "elapsed", "elapsed_s", "t", "t_s", "seconds"):
        return "elapsed"
    if h in ("time", "timestamp", "time_ns", "timestamp_ns"):
        return "epoch_ns"
    return None


# --- phyphox ----------------------------------------------------------------------------------


def _is_phyphox(raw: bytes) -> bool:
    head = _head(raw).lower()
    return "time (s)" in head


def _phyphox_device(files: dict[str, bytes], path: Path) -> tuple[str | None, str | None]:
    """(device model, platform) from meta/device.csv's property/value pairs."""
    for name, raw in files.items():
        if _stem(name) == "device" and "meta" in name.lower():
            props = {r[0]: r[1] for r in text_rows(raw, _where(path, name))[1:] if len(r) >= 2}
            brand = props.get("deviceBrand", "")
            model = props.get("deviceModel") or None
            if brand.lower() == "apple":
                return model, "ios"
            return model, ("android" if props.get("deviceBaseOS") is not None or brand else None)
    return None, None


def _phyphox(files: dict[str, bytes], path: Path, skip_bad: bool) -> Recording:
    series: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    used: dict[str, str] = {}
    notes: list[Text] = []
    linear = []
    rest: list[_Rest] = []  # the columns not used: kept in extra or named (_merge)
    for name, raw in files.items():
        if not _is_phyphox(raw):
            continue  # meta/device.csv, meta/time.csv
        header, data, not_numbers = _table(raw, name, path, skip_bad, notes)
        lower = [h.lower() for h in header]
        if not lower or not re.match(r"^time \((.+)\)$", lower[0]):
            continue
        taken = {0}  # columns that become channels (or are left out with a note of their own)
        t = data[:, 0] * to_si(1.0, _unit(re.match(r"^time \((.+)\)$", lower[0]).group(1)))
        file_role = _PHYPHOX_FILES.get(_stem(name))
        triads: dict[str, dict[str, tuple[int, str]]] = {}
        for j, h in enumerate(lower[1:], start=1):
            m = _PHYPHOX_COLUMN.match(h)
            if not m:
                if h.startswith("pressure (") and "pressure" not in series:
                    unit = _unit(header[j][header[j].rfind("(") + 1 : -1])
                    series["pressure"] = (t, data[:, j] * to_si(1.0, unit))
                    used["pressure"] = name
                    taken.add(j)
                elif h.startswith("absolute"):  # phyphox's |v|: the triad's own norm, redundant
                    taken.add(j)
                continue
            word, ax, unit = m.groups()
            role = (
                {
                    "acceleration": "acc",
                    "accelerometer": "acc",  # x-io's NGIMU/x-IMU3 and many loggers
                    "linear acceleration": "linacc",
                    "gyroscope": "gyr",
                    "magnetic field": "mag",
                    "magnetometer": "mag",
                }.get(word)
                or file_role
                or _role_from_unit(_unit(unit))
            )
            if role is None:
                continue
            triads.setdefault(role, {})[ax] = (j, _unit(header[j][header[j].rfind("(") + 1 : -1]))
        fed = set()
        for role, cols in triads.items():
            if set(cols) != {"x", "y", "z"}:
                continue
            v = np.column_stack([data[:, cols[a][0]] * to_si(1.0, cols[a][1]) for a in "xyz"])
            if role == "acc" and file_role is None and _gravity_free(v):
                role = "linacc"  # a renamed file: its size says gravity is removed
            if role == "linacc":
                linear.append(name)
                taken.update(j for j, _ in cols.values())
                continue
            if role in series:
                continue  # a second triad of the same sensor: its columns are the rest's
            series[role] = (t, v)
            used[role] = name
            fed.add(role)
            taken.update(j for j, _ in cols.values())
        rest.append(_rest(name, t, header, data, not_numbers, taken, fed))
    if linear:
        notes.append(
            Text(
                "{files}: linear acceleration (gravity removed) is not what an accelerometer measures; left out "
                '(record with "Acceleration (with g)")',
                "{files}: линейное ускорение (без g) — не то, что измеряет акселерометр; не использовано "
                "(запишите эксперимент «Ускорение (с g)»)",
                files=", ".join(linear),
            )
        )
    if not series:
        if linear:
            raise DataFormatError(
                "this phyphox export has only linear acceleration (gravity removed), which is not what an "
                'accelerometer measures; record with the experiment "Acceleration (with g)"',
                path=path,
                ru="в этом экспорте phyphox только линейное ускорение (без g), а акселерометр измеряет другое; "
                "запишите эксперимент «Ускорение (с g)»",
            )
        _refuse_non_inertial(files, path)
    device, platform = _phyphox_device(files, path)
    meta = {"source": "phone:phyphox", "app": "phyphox", "device": device, "platform": platform}
    return _merge(series, meta, path, notes, used, rest=rest, epoch0=_phyphox_start(files, path))


def _phyphox_start(files: dict[str, bytes], path: Path) -> float | None:
    """The Unix time at experiment time 0, from meta/time.csv's first START event (its
    "experiment time" and "system time", s); None without one."""
    for name, raw in files.items():
        if _stem(name) == "time" and "meta" in name.lower():
            rows = text_rows(raw, _where(path, name))
            if not rows:
                return None
            head = [h.lower() for h in rows[0]]
            if not {"event", "experiment time", "system time"} <= set(head):
                return None
            e, x, u = (head.index(k) for k in ("event", "experiment time", "system time"))
            for r in rows[1:]:
                if len(r) > max(e, x, u) and r[e].upper() == "START":
                    try:
                        return float(r[u]) - float(r[x])
                    except ValueError:
                        return None
    return None


def _unit(u: str) -> str:
    """A unit spelling as phyphox writes it ("m/s^2", "µT") -> its key in imukit.units."""
    return unit_key(u) or u.strip()


def _role_from_unit(unit: str) -> str | None:
    try:
        q = quantity(unit)
    except Exception:
        return None
    return {"acceleration": "acc", "angular_rate": "gyr", "magnetic_field": "mag"}.get(q)


def _gravity_free(v: np.ndarray) -> bool:
    """True when the median size is far below g: gravity has been taken out."""
    size = np.linalg.norm(v, axis=1)
    size = size[np.isfinite(size)]
    return bool(len(size)) and float(np.median(size)) < 0.5 * G0


# --- Sensor Logger --------------------------------------------------------------------------


def _is_sensor_logger(name: str, raw: bytes) -> bool:
    stem = _stem(name).replace("_", "").replace(" ", "")
    head = _head(raw).lower().replace('"', "")
    if stem == "metadata" and "platform" in head:
        return True
    cols = [c.strip() for c in re.split(r"[,;\t]", head)]
    if "seconds_elapsed" in cols or ("time" in cols and {"x", "y", "z"} <= set(cols)):
        return True
    return stem in SENSOR_LOGGER_FILES and sum(1 for c in cols if _axis(c)) >= 3


def is_phone_file(name: str, head: bytes) -> str | None:
    """ "sensorlogger" or "phyphox" when one CSV (its name and first bytes) is that app's file.

    For imukit.io.reader.load, which reads other CSVs itself: Sensor Logger's by its
    ``seconds_elapsed`` column or its file name with its layout; phyphox's by ``Time (s)``.
    """
    cols = [c.strip() for c in re.split(r"[,;\t]", _head(head).lower().replace('"', ""))]
    stem = _stem(name).replace("_", "").replace(" ", "")
    if "seconds_elapsed" in cols or (
        (stem in SENSOR_LOGGER_FILES or stem == "metadata") and _is_sensor_logger(name, head)
    ):
        return "sensorlogger"
    if _is_phyphox(head):
        return "phyphox"
    return None


def _metadata(files: dict[str, bytes], path: Path) -> dict[str, str]:
    """Metadata.csv as {column: value} (its first data row)."""
    for name, raw in files.items():
        if _stem(name) == "metadata":
            rows = text_rows(raw, _where(path, name))
            if len(rows) < 2:
                return {}
            return {h.lower(): v for h, v in zip(rows[0], rows[1], strict=False)}
    return {}


def _sl_table(
    raw: bytes, name: str, path: Path, skip_bad: bool, notes: list[Text]
) -> tuple[dict[str, np.ndarray], tuple]:
    """{"_t": seconds, "x", "y", "z" (and other numeric columns by name)}, and the file's
    (header, data, columns not a number on every line) for the columns no channel uses."""
    header, data, not_numbers = _table(raw, name, path, skip_bad, notes)
    cols: dict[str, np.ndarray] = {}
    t_elapsed = t_epoch = None
    for j, h in enumerate(header):
        kind = _time_kind(h)
        if kind == "elapsed" and t_elapsed is None:
            t_elapsed = data[:, j]
        elif kind == "epoch_ns" and t_epoch is None:
            t_epoch = data[:, j]
        ax = _axis(h)
        if ax and ax not in cols:
            cols[ax] = data[:, j]
        cols.setdefault(h.strip().lower(), data[:, j])
    cols["_start"] = np.array(np.nan)  # Unix time at _t = 0, s (NaN: the file does not say)
    if t_elapsed is not None and np.isfinite(t_elapsed).any():
        cols["_t"] = t_elapsed  # seconds since the start: survives a spreadsheet's rounding
        if t_epoch is not None and np.isfinite(t_epoch - t_elapsed).any():
            cols["_start"] = np.array(np.nanmedian(t_epoch * 1e-9 - t_elapsed))
    elif t_epoch is not None and np.isfinite(t_epoch).any():
        cols["_t"] = (t_epoch - np.nanmin(t_epoch)) * 1e-9
        cols["_start"] = np.array(np.nanmin(t_epoch) * 1e-9)
        cols["_epoch_only"] = np.array(True)
    else:
        raise DataFormatError(
            f"{name}: no time column (seconds_elapsed or time) among {', '.join(header)}; rename it back",
            path=path,
            ru=f"{name}: нет столбца времени (seconds_elapsed или time) среди {', '.join(header)}; "
            "верните ему прежнее имя",
        )
    return cols, (header, data, not_numbers)


def _sensor_logger(
    files: dict[str, bytes], path: Path, platform: str | None, uncalibrated: bool, skip_bad: bool
) -> Recording:
    tables: dict[str, dict[str, np.ndarray]] = {}
    names: dict[str, str] = {}
    whole: dict[str, tuple] = {}  # role -> the file's (header, data, not_numbers)
    notes: list[Text] = []
    for name, raw in files.items():
        role = SENSOR_LOGGER_FILES.get(_stem(name).replace("_", "").replace(" ", ""))
        if role is None or not _head(raw):
            continue
        tb, whole[role] = _sl_table(raw, name, path, skip_bad, notes)
        if role == "baro":
            if "pressure" not in tb:
                raise DataFormatError(
                    f"{name}: no pressure column; rename it back to pressure",
                    path=path,
                    ru=f"{name}: нет столбца pressure; верните ему прежнее имя",
                )
        elif not {"x", "y", "z"} <= set(tb):
            found = ", ".join(k for k in tb if not k.startswith("_"))
            raise DataFormatError(
                f"{name}: the x, y, z columns are not recognisable (found {found}); name them x, y, z "
                "(or acc_x, X (m/s^2), ...) as Sensor Logger wrote them",
                path=path,
                ru=f"{name}: не распознаются столбцы x, y, z (есть {found}); назовите их x, y, z "
                "(или acc_x, X (m/s^2), ...), как их записал Sensor Logger",
            )
        tables[role] = tb
        names[role] = name
    if not tables:
        if _metadata(files, path) or any(_stem(n) in _OTHER_FILES for n in files):
            _refuse_non_inertial(files, path)
        raise DataFormatError(
            "a Sensor Logger CSV is recognised by its file name (TotalAcceleration.csv, Gyroscope.csv, "
            "Magnetometer.csv, Barometer.csv, ...); keep the original names or import the whole zip",
            path=path,
            ru="CSV из Sensor Logger распознаётся по имени файла (TotalAcceleration.csv, Gyroscope.csv, "
            "Magnetometer.csv, Barometer.csv, ...); сохраните исходные имена или импортируйте весь zip",
        )
    epoch0 = _one_start(tables)
    meta_row = _metadata(files, path)
    named = meta_row.get("platform", "").strip().lower()
    if platform is None and named in ("ios", "android"):
        platform = named
    platform = platform.lower() if platform else None
    standard = meta_row.get("standardisation", "").strip().lower() == "true"
    # iOS, not standardised: acceleration and gravity have the opposite sign to Android's,
    # the uncalibrated accelerometer is in g (UNITS.md, COORDINATES.md)
    ios_raw = platform == "ios" and not standard

    def xyz(tb):
        return np.column_stack([tb["x"], tb["y"], tb["z"]])

    series: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    used: dict[str, str] = {}
    acc_from = _pick_acc(tables, uncalibrated, platform)
    if acc_from == "acc_uncal":
        if platform is None:
            raise DataFormatError(
                "AccelerometerUncalibrated.csv without a platform: say --platform ios or --platform android "
                "(iOS writes it in g with the opposite sign)",
                path=path,
                ru="AccelerometerUncalibrated.csv без платформы: укажите --platform ios или --platform android "
                "(iOS пишет его в g и с обратным знаком)",
            )
        tb = tables["acc_uncal"]
        a = xyz(tb) * (-G0 if ios_raw else 1.0)
        series["acc"] = (tb["_t"], a)
        used["acc"] = names["acc_uncal"]
        if not uncalibrated:
            notes.append(
                Text(
                    "acceleration from {f}: there is no TotalAcceleration.csv or Gravity.csv",
                    "ускорение взято из {f}: нет TotalAcceleration.csv или Gravity.csv",
                    f=names["acc_uncal"],
                )
            )
    elif acc_from == "total":
        series["acc"] = (tables["total"]["_t"], xyz(tables["total"]))
        used["acc"] = names["total"]
    elif acc_from == "linear+gravity":
        if platform is None:
            raise DataFormatError(
                "Accelerometer.csv + Gravity.csv without a platform: say --platform ios or --platform android "
                "(iOS reports acceleration with the opposite sign)",
                path=path,
                ru="Accelerometer.csv + Gravity.csv без платформы: укажите --platform ios или --platform android "
                "(iOS даёт ускорение с обратным знаком)",
            )
        lin, grav = tables["linear"], tables["gravity"]
        g_on_lin = np.column_stack([_interp_within(lin["_t"], grav["_t"], grav[a]) for a in "xyz"])
        total = xyz(lin) + g_on_lin
        series["acc"] = (lin["_t"], -total if ios_raw else total)
        used["acc"] = f"{names['linear']} + {names['gravity']}"
        notes.append(
            Text(
                "acceleration rebuilt as {a} + {g} ({how})",
                "ускорение восстановлено как {a} + {g} ({how})",
                a=names["linear"],
                g=names["gravity"],
                how=Text("iOS sign turned to specific force", "знак iOS приведён к удельной силе")
                if ios_raw
                else Text("Android convention", "соглашение Android"),
            )
        )
    elif acc_from == "linear-with-g":
        lin = tables["linear"]
        series["acc"] = (lin["_t"], -xyz(lin) if ios_raw else xyz(lin))
        used["acc"] = names["linear"]
    elif "linear" in tables:
        notes.append(
            Text(
                "{f} left out: it is user acceleration with gravity removed, not what an accelerometer "
                "measures, and there is no TotalAcceleration.csv or Gravity.csv to rebuild it",
                "{f} не использован: это ускорение пользователя без силы тяжести, а не то, что измеряет "
                "акселерометр, и нет TotalAcceleration.csv или Gravity.csv, чтобы его восстановить",
                f=names["linear"],
            )
        )
    for ch in ("gyr", "mag"):
        key = f"{ch}_uncal" if uncalibrated and f"{ch}_uncal" in tables else ch
        if key not in tables and f"{ch}_uncal" in tables:
            key = f"{ch}_uncal"
        if key in tables:
            series[ch] = (tables[key]["_t"], xyz(tables[key]))
            used[ch] = names[key]
    raw_mag = None
    if used.get("mag") == names.get("mag") and "mag_uncal" in tables:
        # the phone's calibrated field is its raw field less a hard-iron estimate: both sizes,
        # and that estimate, say whose the field is when it is not the Earth's
        cal, unc = tables["mag"], tables["mag_uncal"]
        on_unc = np.column_stack([_interp_within(unc["_t"], cal["_t"], cal[a]) for a in "xyz"])
        ok = np.isfinite(on_unc).all(axis=1)
        if ok.any():
            raw_mag = {
                "file": names["mag_uncal"],
                "size": float(np.median(np.linalg.norm(xyz(unc), axis=1))),
                "offset": np.median(xyz(unc)[ok] - on_unc[ok], axis=0),
            }
    if "baro" in tables:
        series["pressure"] = (tables["baro"]["_t"], tables["baro"]["pressure"] * 100.0)  # mbar
        used["pressure"] = names["baro"]
    if not series:
        if "linear" in tables:
            raise DataFormatError(
                "Accelerometer.csv has gravity removed and nothing else is inertial here; export "
                "TotalAcceleration (Android) or Gravity too, so the accelerometer's specific force can be rebuilt",
                path=path,
                ru="в Accelerometer.csv вычтена сила тяжести, а других инерциальных данных нет; экспортируйте "
                "TotalAcceleration (Android) или ещё Gravity, чтобы восстановить удельную силу акселерометра",
            )
        _refuse_non_inertial(files, path)
    meta = {
        "source": "phone:sensorlogger",
        "app": "Sensor Logger",
        "app_version": meta_row.get("appversion") or None,
        "device": meta_row.get("device name") or None,
        "platform": platform,
        "standardisation": standard,
        "uncalibrated": uncalibrated,
    }
    if raw_mag is not None:
        meta["phone_mag_offset_uT"] = [round(float(v), 3) for v in raw_mag["offset"]]
    # every file read, with what of it became channels: the rest is kept or named (_merge)
    acc_file = {"linear+gravity": "linear", "linear-with-g": "linear"}.get(acc_from, acc_from)
    fed = {acc_file: {"acc"}, "baro": {"pressure"}}
    fed.update({r: {ch} for ch in ("gyr", "mag") for r in tables if used.get(ch) == names[r]})
    xyz_used = set(fed) - {"baro"} | ({"gravity"} if acc_from == "linear+gravity" else set())
    rest = []
    for r, (header, data, not_numbers) in whole.items():
        taken = set()
        seen_axes = set()
        for j, h in enumerate(header):
            ax = _axis(h)
            if _time_kind(h) or (r == "baro" and h.strip().lower() == "pressure"):
                taken.add(j)
            elif ax and ax not in seen_axes and r in xyz_used:
                taken.add(j)
            seen_axes |= {ax} if ax else set()
        rest.append(
            _rest(names[r], tables[r]["_t"], header, data, not_numbers, taken, fed.get(r, set()))
        )
    not_read = sorted(
        n for n in files if _stem(n).replace("_", "").replace(" ", "") in _OTHER_FILES
    )
    return _merge(series, meta, path, notes, used, raw_mag, rest, not_read, epoch0)


def _one_start(tables: dict) -> float | None:
    """The Unix time at the files' common t = 0 (their seconds_elapsed's); a file with only
    epoch stamps (``time``: a spreadsheet dropped the other) is moved onto that zero in place,
    so that its samples line up with the other files' (each was counted from its own first)."""
    starts = {r: float(tb["_start"]) for r, tb in tables.items() if np.isfinite(tb["_start"])}
    if not starts:
        return None
    elapsed = [v for r, v in starts.items() if "_epoch_only" not in tables[r]]
    zero = float(np.median(elapsed)) if elapsed else min(starts.values())
    for r, tb in tables.items():
        if "_epoch_only" in tb:
            tb["_t"] = tb["_t"] + (starts[r] - zero)
    return zero


def _pick_acc(tables: dict, uncalibrated: bool, platform: str | None) -> str | None:
    """Where the accelerometer's specific force comes from."""
    if uncalibrated and "acc_uncal" in tables:
        return "acc_uncal"
    if "total" in tables:
        return "total"
    if "linear" in tables and "gravity" in tables:
        return "linear+gravity"
    if "linear" in tables:
        lin = tables["linear"]
        v = np.column_stack([lin["x"], lin["y"], lin["z"]])
        if not _gravity_free(v):
            return "linear-with-g"  # some versions wrote the total into Accelerometer.csv
    if "acc_uncal" in tables:
        return "acc_uncal"
    return None


def _refuse_non_inertial(files: dict[str, bytes], path: Path):
    kinds = []
    for name in files:
        k = _OTHER_FILES.get(_stem(name).replace("_", "").replace(" ", ""))
        if k and k not in kinds:
            kinds.append(k)
    if kinds:
        raise DataFormatError(
            f"this export holds only {', '.join(k[0] for k in kinds)} data: no accelerometer, gyroscope, "
            "magnetometer or barometer to import; enable those sensors in the app and record again",
            path=path,
            ru=f"в этом экспорте только данные {', '.join(k[1] for k in kinds)}: нет акселерометра, гироскопа, "
            "магнитометра или барометра; включите эти датчики в приложении и запишите заново",
        )
    shown = ", ".join(sorted(Path(n).name for n in files)[:4]) + (", …" if len(files) > 4 else "")
    known = set(SENSOR_LOGGER_FILES) | set(_PHYPHOX_FILES) | set(_OTHER_FILES) | {"metadata"}
    stems = {_stem(n) for n in files} | {_stem(n).replace("_", "").replace(" ", "") for n in files}
    if (path.is_dir() or path.suffix.lower() == ".zip") and not stems & known:
        # a maker's folder of recordings: not an export whose sensors are missing
        first = sorted(files)[0]
        raise DataFormatError(
            Text(
                "{what} of CSV files ({names}), not a phone export (phyphox, Sensor Logger): "
                "give one recording, e.g. {example}",
                "{what_ru} с CSV-файлами ({names}), а не экспорт с телефона (phyphox, Sensor "
                "Logger): укажите одну запись, например {example}",
                what="a folder" if path.is_dir() else "a zip",
                what_ru="папка" if path.is_dir() else "zip-архив",
                names=shown,
                example=path / first if path.is_dir() else first,
            ),
            path=path,
        )
    raise NoInertialData(
        Text(
            "no accelerometer, gyroscope, magnetometer or barometer data in {names} (Gravity.csv is "
            "the phone's estimate of gravity, Metadata.csv its settings); give the whole export, its "
            "zip or folder, recorded with those sensors",
            "в {names} нет данных акселерометра, гироскопа, магнитометра или барометра (Gravity.csv — "
            "оценка силы тяжести телефоном, Metadata.csv — его настройки); укажите весь экспорт, его "
            "zip или папку, записанный с этими датчиками",
            names=shown,
        ),
        path=path,
    )


# --- one time base ----------------------------------------------------------------------------


@dataclasses.dataclass
class _Rest:
    """The columns of one file read that no channel uses, on that file's own time stamps."""

    file: str
    t: np.ndarray  # the file's stamps in seconds, one per row of ``columns``
    fed: set  # the channels this file's rows became (its stamps are theirs)
    columns: list  # (header, values): numbers on every line
    not_numbers: list  # headers of columns with text or empty cells: left out


def _rest(name, t, header, data, not_numbers, taken, fed) -> _Rest:
    other = [j for j in range(len(header)) if j not in taken and header[j].strip()]
    return _Rest(
        name,
        np.asarray(t, float),
        set(fed),
        [(header[j].strip(), data[:, j]) for j in other if j not in not_numbers],
        [header[j].strip() for j in other if j in not_numbers],
    )


def _same_stamps(t: np.ndarray, stamps: np.ndarray) -> np.ndarray | None:
    """The rows of ``t`` whose stamp is exactly each of ``stamps`` (each found once), or None."""
    order = np.argsort(t, kind="stable")
    st = t[order]
    pos = np.searchsorted(st, stamps)
    if not len(st) or (pos >= len(st)).any() or (st[pos] != stamps).any():
        return None
    after = np.minimum(pos + 1, len(st) - 1)
    if ((after != pos) & (st[after] == stamps)).any():
        return None  # a repeated stamp: which row is meant is not known
    return order[pos]


def _clean(t: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray, int, int, int]:
    """Finite rows, time strictly increasing: (rows kept, in order; their t; rows left out,
    stamps moved, stamps dropped). The values are ``v[rows]``.

    Repeated or slightly out-of-order stamps are moved between their neighbours (the input
    layer's repair: every sample kept); stamps too disordered for that are sorted and the
    repeats dropped.
    """
    ok = np.isfinite(t) & (np.isfinite(v).all(axis=1) if v.ndim == 2 else np.isfinite(v))
    bad = int((~ok).sum())
    rows = np.flatnonzero(ok)
    t = t[rows]
    try:
        fixed, moved, resets = timebase.repair(t)
    except timebase.TimeOrderError:
        resets = [0]
    if not resets:
        return rows, fixed, bad, moved, 0
    order = np.argsort(t, kind="stable")
    rows, t = rows[order], t[order]
    keep = np.concatenate([[True], np.diff(t) > 0])
    return rows[keep], t[keep], bad, 0, int((~keep).sum())


def _gaps(t: np.ndarray) -> list[tuple[float, float]]:
    """(last stamp before, first stamp after) of every gap in ``t`` (the input layer's rule)."""
    return [(g.t0, g.t1) for g in timebase.find_gaps(t)]


def _interp_within(t: np.ndarray, tk: np.ndarray, vk: np.ndarray) -> np.ndarray:
    """Linear interpolation, NaN where ``t`` falls in a gap of ``tk`` or outside it."""
    out = np.interp(t, tk, vk)
    out[(t < tk[0]) | (t > tk[-1])] = np.nan
    for a, b in _gaps(tk):
        out[(t > a) & (t < b)] = np.nan
    return out


def _merge(
    series: dict,
    meta: dict,
    path: Path,
    notes: list[Text],
    used: dict,
    raw_mag: dict | None = None,
    rest: list[_Rest] = (),
    not_read: list[str] = (),
    epoch0: float | None = None,
) -> Recording:
    """One Recording from the sensors' ``series`` (t from 0 at the first kept sample);
    ``epoch0``: the Unix time of the series' t = 0, when the export says it."""
    cleaned, rows_of = {}, {}
    for k, (t_raw, v) in series.items():
        t_raw, v = np.asarray(t_raw, float), np.asarray(v, float)
        rows, t, bad, moved, dup = _clean(t_raw, v)
        v = v[rows]
        if moved:
            notes.append(
                Text(
                    "{f}: {n} repeated or out-of-order time stamp(s) moved between their neighbours",
                    "{f}: повторов и перестановок отметок времени исправлено: {n} (поставлены между соседними)",
                    f=used[k],
                    n=moved,
                )
            )
        if dup:
            notes.append(
                Text(
                    "{f}: {n} repeated time stamp(s) dropped (the phone sent the same stamp twice)",
                    "{f}: отброшено повторов отметок времени: {n} (телефон прислал одну отметку дважды)",
                    f=used[k],
                    n=dup,
                )
            )
        if bad:
            notes.append(
                Text(
                    "{f}: {n} row(s) without a complete value left out",
                    "{f}: пропущено строк без полного значения: {n}",
                    f=used[k],
                    n=bad,
                )
            )
        if len(t) >= 2:
            cleaned[k] = (t, v)
            rows_of[k] = (rows, t_raw[rows])
    series = cleaned
    if not series:
        raise DataFormatError(
            "fewer than two valid samples in every sensor",
            path=path,
            ru="у каждого датчика меньше двух верных отсчётов",
        )

    rates = {k: timebase.mean_rate(t) for k, (t, _) in series.items()}
    base = (
        "acc"
        if "acc" in series
        else max((k for k in series if k != "pressure"), key=lambda k: rates[k], default="pressure")
    )
    t = series[base][0]
    kw = {}
    keep = np.ones(len(t), bool)
    for k, (tk, vk) in series.items():
        if k == base:
            kw[k] = vk
            continue
        cols = vk if vk.ndim == 2 else vk[:, None]
        vals = np.column_stack([_interp_within(t, tk, cols[:, j]) for j in range(cols.shape[1])])
        kw[k] = vals if vk.ndim == 2 else vals[:, 0]
        keep &= np.isfinite(vals).all(axis=1)
    if not keep.any():
        raise DataFormatError(
            "the sensors' time spans do not overlap",
            path=path,
            ru="интервалы времени датчиков не пересекаются",
        )
    t_all, t = t, t[keep]
    kw = {k: v[keep] for k, v in kw.items()}
    t0 = float(t[0])
    gaps = []
    for k, (tk, _) in series.items():
        for a, b in _gaps(tk):
            n_out = int(((t_all > a) & (t_all < b)).sum()) if k != base else 0
            a, b = a - t0, b - t0
            gaps.append({"sensor": k, "from_s": a, "to_s": b})
            more = Text(
                "; the {n} {base} sample(s) in it are left out",
                "; {n} отсчётов канала {base} в нём не вошли",
                n=n_out,
                base=base,
            )
            notes.append(
                Text(
                    "{f}: no data for {d:.1f} s ({a:.2f}–{b:.2f} s): kept as a gap, nothing filled in{more}",
                    "{f}: нет данных {d:.1f} с ({a:.2f}–{b:.2f} с): оставлено разрывом, ничего не досчитано{more}",
                    f=used[k],
                    d=b - a,
                    a=a,
                    b=b,
                    more=more if n_out else "",
                )
            )
    rows, stamps = rows_of[base][0][keep], rows_of[base][1][keep]
    extra, more_notes = _kept(rest, base, rows, stamps, used, not_read)
    notes.extend(more_notes)
    notes.extend(_plausibility(kw, used, raw_mag))
    meta = {
        **{k: v for k, v in meta.items() if v is not None},
        "sample_rate_hz": round(rates[base], 3),
        "time_base": base,
        "sensor_rates_hz": {k: round(r, 3) for k, r in rates.items()},
        # interpolated: the sensors whose stamps are not the base's (on the same, it is exact)
        "resampled": sorted(
            k for k, (tk, _) in series.items() if k != base and _same_stamps(tk, t) is None
        ),
        "files": used,
        "t0_s": t0,
        **(timebase.origin(epoch0 + t0) if epoch0 is not None else {}),
        "gaps": gaps,
        "notes": [n.to_dict() for n in notes],
    }
    return Recording(t - t0, meta=meta, extra=extra, **kw)


def _kept(rest, base, rows, stamps, used, not_read) -> tuple[dict, list[Text]]:
    """The columns no channel uses: ``extra`` and the notes saying what was kept, what not.

    A column of the file the time base comes from is kept as recorded, row for row. A column
    of another file is kept only when that file has a row at exactly each base stamp (a phone
    writes some streams on one clock: Sensor Logger's Gravity.csv beside TotalAcceleration.csv);
    a column on other stamps would need interpolating, which would invent values: left out and
    named, as is a column with text or empty cells.
    """
    extra: dict[str, np.ndarray] = {}
    taken = set(ALL_COLUMNS)
    left_out, unreadable = [], []
    for r in rest:
        if not r.columns and not r.not_numbers:
            continue
        own = base in r.fed
        here = rows if own else _same_stamps(r.t, stamps)
        if here is None and r.columns:
            left_out.append(grouped([f"{r.file} {h}" for h, _ in r.columns]))
        for h, col in r.columns if here is not None else ():
            # the base file's columns by their own names; another file's after the file's name
            # ("Gravity.csv x": not read back as a channel, as "Accelerometer_x" would be)
            name = h if own else f"{Path(r.file).name} {h}"
            key, k = name, 1
            while key in taken:  # a name used twice, or a channel column's: numbered
                k += 1
                key = f"{name}_{k}"
            taken.add(key)
            extra[key] = col[here]
        if r.not_numbers:
            unreadable.append(f"{r.file}: {', '.join(r.not_numbers)}")
    notes = []
    if extra:
        notes.append(
            Text(
                "columns kept as they are, not used: {cols}",
                "столбцы сохранены как есть, но не используются: {cols}",
                cols=grouped(list(extra)),  # Gravity.csv z/y/x: two terminal lines, not three
            )
        )
    parts = []
    if left_out:
        parts.append(
            Text(
                "not kept, on other time stamps than {b}'s (imukit does not interpolate): {cols}",
                "не сохранены, отметки времени не те, что у {b} (imukit не интерполирует): {cols}",
                b=used[base],
                cols=", ".join(left_out),
            )
        )
    if unreadable:
        parts.append(
            Text(
                "columns not used, not numbers on every line (left out): {cols}",
                "не используются столбцы, где не везде числа (не сохранены): {cols}",
                cols="; ".join(unreadable),
            )
        )
    if not_read:
        parts.append(
            Text(
                "files not read (no inertial data): {files}",
                "файлы не прочитаны (нет инерциальных данных): {files}",
                files=", ".join(not_read),
            )
        )
    if parts:
        joined = "; ".join(f"{{p{i}}}" for i in range(len(parts)))
        notes.append(Text(joined, joined, **{f"p{i}": p for i, p in enumerate(parts)}))
    return extra, notes


def _plausibility(kw: dict, used: dict, raw_mag: dict | None = None) -> list[Text]:
    """Notes when a size is far from what the Earth gives (kept as recorded: a note, not a fix)."""
    notes = []
    if "acc" in kw:
        a = float(np.median(np.linalg.norm(kw["acc"], axis=1)))
        if not 0.7 * G0 <= a <= 1.3 * G0:
            notes.append(
                Text(
                    "{f}: the acceleration's median size is {a:.2f} m/s², far from g = 9.81: is gravity "
                    "included (a specific force)?",
                    "{f}: медианная величина ускорения {a:.2f} м/с², далеко от g = 9,81: входит ли в "
                    "неё сила тяжести (удельная сила)?",
                    f=used["acc"],
                    a=a,
                )
            )
    if "mag" in kw:
        m = float(np.median(np.linalg.norm(kw["mag"], axis=1)))
        # what and what to do, in two terminal lines; the phone's estimate is in
        # meta["phone_mag_offset_uT"], the why in DESIGN.md ("Phone exports")
        if not 20.0 <= m <= 70.0 and raw_mag is not None:
            notes.append(
                Text(
                    "{f}: {m:.1f} µT, not the Earth's 20–70: the phone's hard-iron estimate, "
                    "{b:.1f} µT, is off (kept as is; imukit calibrate mag)",
                    "{f}: {m:.1f} мкТл, а не земные 20–70: оценка hard iron телефона, {b:.1f} мкТл, "
                    "неверна (оставлено; imukit calibrate mag)",
                    f=used["mag"],
                    m=m,
                    b=float(np.linalg.norm(raw_mag["offset"])),
                )
            )
        elif not 20.0 <= m <= 70.0 and "uncalibrated" in used["mag"].lower():
            notes.append(
                Text(
                    "{f}: {m:.1f} µT, not the Earth's 20–70: the raw field holds the phone's own "
                    "hard iron (imukit calibrate mag)",
                    "{f}: {m:.1f} мкТл, а не земные 20–70: в сыром поле есть hard iron самого "
                    "телефона (imukit calibrate mag)",
                    f=used["mag"],
                    m=m,
                )
            )
        elif not 20.0 <= m <= 70.0:
            notes.append(
                Text(
                    "{f}: {m:.1f} µT, not the Earth's 20–70: steel or a magnet nearby, or the "
                    "phone's compass calibration is off",
                    "{f}: {m:.1f} мкТл, а не земные 20–70: рядом сталь или магнит, или у телефона "
                    "сбита калибровка компаса",
                    f=used["mag"],
                    m=m,
                )
            )
    return notes
