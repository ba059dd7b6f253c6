"""Recording: time plus named sensor channels plus metadata, and its files.

Channels (SI units, DESIGN.md): ``acc`` (N, 3) m/s², ``gyr`` (N, 3) rad/s,
``mag`` (N, 3) µT, ``pressure`` (N,) Pa, ``temp`` (N,) °C; ``t`` (N,) s is required.
Files: the imukit CSV (optionally gzipped, ``.csv.gz``) and ``.npz``.
"""

from __future__ import annotations

import dataclasses
import gzip
import io
import json
import os
import zlib
from collections.abc import Iterable
from pathlib import Path

import numpy as np

from imukit.errors import DataFormatError

MAGIC = "# imukit-recording 1"
TRIADS = ("acc", "gyr", "mag")
SCALARS = ("pressure", "temp")
CHANNELS = TRIADS + SCALARS
AXES = ("x", "y", "z")


def channel_columns(name: str) -> list[str]:
    """CSV column names of one channel: ``acc`` -> acc_x, acc_y, acc_z."""
    return [f"{name}_{a}" for a in AXES] if name in TRIADS else [name]


ALL_COLUMNS = ["t"] + [c for ch in CHANNELS for c in channel_columns(ch)]


@dataclasses.dataclass
class Recording:
    """A time series from one sensor board; every channel shares the time vector ``t``.

    Build one with keyword arrays, e.g. ``Recording(t, acc=a, gyr=w, meta={...})``.
    ``meta`` is free JSON-able metadata; ``sample_rate_hz`` and ``source`` are customary.
    """

    t: np.ndarray
    acc: np.ndarray | None = None
    gyr: np.ndarray | None = None
    mag: np.ndarray | None = None
    pressure: np.ndarray | None = None
    temp: np.ndarray | None = None
    meta: dict = dataclasses.field(default_factory=dict)

    def __post_init__(self) -> None:
        self.t = np.asarray(self.t, dtype=float)
        if self.t.ndim != 1:
            raise DataFormatError(
                f"t must be a 1-D array of seconds, got shape {self.t.shape}",
                ru=f"t должно быть одномерным массивом секунд, а его форма {self.t.shape}",
            )
        n = len(self.t)
        for name in CHANNELS:
            value = getattr(self, name)
            if value is None:
                continue
            value = np.asarray(value, dtype=float)
            want = (n, 3) if name in TRIADS else (n,)
            if value.shape != want:
                raise DataFormatError(
                    f"channel {name} has shape {value.shape}, expected {want}",
                    ru=f"канал {name} имеет форму {value.shape}, ожидалась {want}",
                )
            setattr(self, name, value)
        self.meta = dict(self.meta or {})

    # --- what it holds -------------------------------------------------------------------
    @property
    def channels(self) -> list[str]:
        """Names of the channels present, in the contract's order."""
        return [c for c in CHANNELS if getattr(self, c) is not None]

    def __len__(self) -> int:
        return len(self.t)

    @property
    def duration(self) -> float:
        """Seconds from the first to the last sample."""
        return float(self.t[-1] - self.t[0]) if len(self.t) > 1 else 0.0

    @property
    def sample_rate(self) -> float:
        """Samples per second: the metadata's ``sample_rate_hz``, else 1 / median(Δt)."""
        if "sample_rate_hz" in self.meta:
            return float(self.meta["sample_rate_hz"])
        if len(self.t) < 2:
            raise DataFormatError(
                "a recording of fewer than two samples has no sample rate",
                ru="у записи короче двух отсчётов нет частоты дискретизации",
            )
        return float(1.0 / np.median(np.diff(self.t)))

    @property
    def dt(self) -> float:
        """The nominal sample period, s."""
        return 1.0 / self.sample_rate

    def require(self, *names: str) -> None:
        """Raise a clear error when a channel the caller needs is absent."""
        missing = [n for n in names if getattr(self, n, None) is None]
        if missing:
            have = ", ".join(self.channels) or "none"
            have_ru = ", ".join(self.channels) or "ничего"
            raise DataFormatError(
                f"this recording has no {', '.join(missing)} channel (it has: {have})",
                ru=f"в этой записи нет канала {', '.join(missing)} (есть: {have_ru})",
                path=self.meta.get("path"),
            )

    def validate(self) -> Recording:
        """Check values are finite and time strictly increases; return self."""
        where = self.meta.get("path")
        bad_t = ~np.isfinite(self.t)
        if bad_t.any():
            raise DataFormatError(
                f"t is not finite at sample {int(np.argmax(bad_t))}",
                ru=f"t не является конечным числом в отсчёте {int(np.argmax(bad_t))}",
                path=where,
            )
        if len(self.t) > 1:
            step = np.diff(self.t)
            if (step <= 0).any():
                i = int(np.argmax(step <= 0)) + 1
                raise DataFormatError(
                    f"time does not increase at sample {i} (t = {self.t[i]:g} s after {self.t[i - 1]:g} s)",
                    ru=f"время не возрастает в отсчёте {i} (t = {self.t[i]:g} с после {self.t[i - 1]:g} с)",
                    path=where,
                )
        for name in self.channels:
            v = getattr(self, name)
            bad = ~np.isfinite(v)
            if bad.any():
                i = int(np.argmax(bad.reshape(len(v), -1).any(axis=1)))
                raise DataFormatError(
                    f"{name} is NaN or infinite at sample {i}",
                    ru=f"{name} — NaN или бесконечность в отсчёте {i}",
                    path=where,
                )
        return self

    # --- views ---------------------------------------------------------------------------
    def select(self, index) -> Recording:
        """A new Recording of the samples picked by ``index`` (slice, mask or indices)."""
        kw = {c: getattr(self, c)[index] for c in self.channels}
        return Recording(self.t[index], meta=dict(self.meta), **kw)

    def between(self, t0: float | None = None, t1: float | None = None) -> Recording:
        """Samples with t0 <= t < t1 (seconds, either may be None)."""
        lo = 0 if t0 is None else int(np.searchsorted(self.t, t0, side="left"))
        hi = len(self.t) if t1 is None else int(np.searchsorted(self.t, t1, side="left"))
        return self.select(slice(lo, hi))

    def replace(self, **changes) -> Recording:
        """A copy with some channels (or t, meta) replaced; pass None to drop a channel."""
        kw = {c: getattr(self, c) for c in CHANNELS}
        kw.update(changes)
        t = kw.pop("t", self.t)
        meta = kw.pop("meta", dict(self.meta))
        return Recording(t, meta=meta, **kw)

    def columns(self) -> list[str]:
        """The CSV column names for this recording."""
        return ["t"] + [c for ch in self.channels for c in channel_columns(ch)]

    def as_table(self) -> np.ndarray:
        """All columns side by side, shape (N, len(columns()))."""
        parts = [self.t[:, None]]
        for ch in self.channels:
            v = getattr(self, ch)
            parts.append(v if v.ndim == 2 else v[:, None])
        return np.hstack(parts)

    # --- files ---------------------------------------------------------------------------
    def save(self, path: str | os.PathLike) -> Path:
        """Write ``.csv``, ``.csv.gz`` or ``.npz`` (chosen by the suffix), atomically."""
        path = Path(path)
        kind = _kind(path)
        tmp = path.with_name(path.name + ".part")
        meta = {k: v for k, v in self.meta.items() if k != "path"}
        if kind == "npz":
            arrays = {c: getattr(self, c) for c in self.channels}
            with open(tmp, "wb") as fh:
                np.savez_compressed(fh, t=self.t, meta=np.array(json.dumps(meta)), **arrays)
        else:
            opener = gzip.open if kind == "csv.gz" else open
            with opener(tmp, "wt", encoding="utf-8", newline="\n") as fh:
                fh.write(header_text(self.columns(), meta))
                np.savetxt(fh, self.as_table(), fmt="%.10g", delimiter=",")
        os.replace(tmp, path)
        return path

    @classmethod
    def load(cls, path: str | os.PathLike) -> Recording:
        """Read a recording file; any problem raises DataFormatError naming file and line."""
        return load(path)


def header_text(columns: Iterable[str], meta: dict) -> str:
    """The three header lines of the CSV contract."""
    return (
        f"{MAGIC}\n# {json.dumps(meta, ensure_ascii=False, sort_keys=True)}\n{','.join(columns)}\n"
    )


def _kind(path: Path) -> str:
    name = path.name.lower()
    if name.endswith(".csv.gz"):
        return "csv.gz"
    if name.endswith(".csv"):
        return "csv"
    if name.endswith(".npz"):
        return "npz"
    raise DataFormatError(
        "unknown file type: use .csv, .csv.gz or .npz",
        ru="неизвестный тип файла: используйте .csv, .csv.gz или .npz",
        path=path,
    )


def load(path: str | os.PathLike) -> Recording:
    """Read ``.csv``, ``.csv.gz`` or ``.npz``; see the module docstring for the contract."""
    path = Path(path)
    if not path.exists():
        raise DataFormatError(
            "no such file; check the path", ru="нет такого файла; проверьте путь", path=path
        )
    if path.is_dir():
        raise DataFormatError(
            "this is a folder, not a recording file", ru="это папка, а не файл записи", path=path
        )
    kind = _kind(path)
    if kind == "npz":
        rec = _load_npz(path)
    else:
        rec = _parse_csv(_read_text(path, kind), path)
    rec.meta["path"] = str(path)
    return rec.validate()


def _read_text(path: Path, kind: str) -> str:
    try:
        if kind == "csv.gz":
            with gzip.open(path, "rb") as fh:
                raw = fh.read()
        else:
            raw = path.read_bytes()
    except (EOFError, gzip.BadGzipFile, zlib.error, OSError) as exc:
        raise DataFormatError(
            f"the gzip data is broken or truncated ({exc}); record it again or re-download",
            ru=f"данные gzip повреждены или обрезаны ({exc}); запишите или скачайте файл заново",
            path=path,
        ) from None
    if b"\x00" in raw:
        raise DataFormatError(
            "binary data, not a CSV text file",
            ru="двоичные данные, а не текстовый CSV-файл",
            path=path,
        )
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise DataFormatError(
            "not UTF-8 text (binary garbage?)",
            ru="это не текст UTF-8 (двоичный мусор?)",
            path=path,
            line=line,
        ) from None


def _parse_csv(text: str, path: Path) -> Recording:
    lines = text.splitlines()
    if not any(line.strip() for line in lines):
        raise DataFormatError("the file is empty", ru="файл пуст", path=path)
    meta: dict = {}
    i = 0
    # Comment lines: the magic line, one line of JSON metadata, other comments are ignored.
    while i < len(lines) and (lines[i].startswith("#") or not lines[i].strip()):
        body = lines[i][1:].strip()
        if body.startswith("{"):
            try:
                meta = json.loads(body)
            except json.JSONDecodeError as exc:
                raise DataFormatError(
                    f"the metadata line is not valid JSON ({exc.msg})",
                    ru=f"строка метаданных — некорректный JSON ({exc.msg})",
                    path=path,
                    line=i + 1,
                ) from None
            if not isinstance(meta, dict):
                raise DataFormatError(
                    "the metadata line must be a JSON object",
                    ru="строка метаданных должна быть объектом JSON",
                    path=path,
                    line=i + 1,
                )
        i += 1
    if i >= len(lines):
        raise DataFormatError(
            "no column header line (t,acc_x,...) and no data",
            ru="нет строки заголовка столбцов (t,acc_x,...) и нет данных",
            path=path,
        )
    header_line = i + 1
    columns = [c.strip() for c in lines[i].split(",")]
    _check_columns(columns, path, header_line)
    body_lines = lines[i + 1 :]
    data = _parse_rows(body_lines, len(columns), path, header_line + 1)
    return _from_columns(columns, data, meta, path, header_line + 1)


def _check_columns(columns: list[str], path: Path, line: int) -> None:
    if all(_is_number(c) for c in columns):
        raise DataFormatError(
            "no column header line: the first line is numbers; add t,acc_x,... first",
            ru="нет строки заголовка столбцов: первая строка состоит из чисел; добавьте перед ней t,acc_x,...",
            path=path,
            line=line,
        )
    unknown = [c for c in columns if c not in ALL_COLUMNS]
    if unknown:
        raise DataFormatError(
            f"unknown column(s) {', '.join(unknown)}; allowed: {', '.join(ALL_COLUMNS)}",
            ru=f"неизвестные столбцы {', '.join(unknown)}; допустимы: {', '.join(ALL_COLUMNS)}",
            path=path,
            line=line,
        )
    dup = sorted({c for c in columns if columns.count(c) > 1})
    if dup:
        raise DataFormatError(
            f"column(s) repeated: {', '.join(dup)}",
            ru=f"повторяются столбцы: {', '.join(dup)}",
            path=path,
            line=line,
        )
    if "t" not in columns:
        raise DataFormatError(
            "the column t (time, s) is missing", ru="нет столбца t (время, с)", path=path, line=line
        )
    for ch in TRIADS:
        present = [c for c in channel_columns(ch) if c in columns]
        if present and len(present) != 3:
            missing = [c for c in channel_columns(ch) if c not in columns]
            raise DataFormatError(
                f"channel {ch} is missing column(s) {', '.join(missing)}",
                ru=f"в канале {ch} не хватает столбцов {', '.join(missing)}",
                path=path,
                line=line,
            )


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _parse_rows(rows: list[str], ncol: int, path: Path, first_line: int) -> np.ndarray:
    # Fast path: numpy parses the whole block; only on failure do we walk the lines
    # to name the first bad one.
    content = [r for r in rows if r.strip() and not r.startswith("#")]
    if not content:
        raise DataFormatError(
            "there are no data rows after the header",
            ru="после заголовка нет строк с данными",
            path=path,
            line=first_line,
        )
    try:
        data = np.loadtxt(io.StringIO("\n".join(content)), delimiter=",", ndmin=2, dtype=float)
        if data.shape[1] == ncol:
            return data
    except ValueError:
        pass
    for k, row in enumerate(rows):
        if not row.strip() or row.startswith("#"):
            continue
        cells = row.split(",")
        if len(cells) != ncol:
            raise DataFormatError(
                f"{len(cells)} values where the header has {ncol} columns (truncated line?)",
                ru=f"значений {len(cells)}, а в заголовке {ncol} столбцов (строка обрезана?)",
                path=path,
                line=first_line + k,
            )
        for j, cell in enumerate(cells):
            try:
                float(cell)
            except ValueError:
                raise DataFormatError(
                    f"not a number in column {j + 1}: {cell.strip()[:30]!r}",
                    ru=f"не число в столбце {j + 1}: {cell.strip()[:30]!r}",
                    path=path,
                    line=first_line + k,
                ) from None
    raise DataFormatError(
        "the data rows could not be read as numbers",
        ru="строки данных не читаются как числа",
        path=path,
        line=first_line,
    )


def _from_columns(
    columns: list[str], data: np.ndarray, meta: dict, path: Path, first_line: int
) -> Recording:
    bad = ~np.isfinite(data)
    if bad.any():
        r, c = np.argwhere(bad)[0]
        raise DataFormatError(
            f"{columns[c]} is NaN or infinite",
            ru=f"{columns[c]} — NaN или бесконечность",
            path=path,
            line=first_line + int(r),
        )
    t = data[:, columns.index("t")]
    step = np.diff(t)
    if (step <= 0).any():
        r = int(np.argmax(step <= 0)) + 1
        raise DataFormatError(
            f"time does not increase (t = {t[r]:g} s after {t[r - 1]:g} s)",
            ru=f"время не возрастает (t = {t[r]:g} с после {t[r - 1]:g} с)",
            path=path,
            line=first_line + r,
        )
    kw = {}
    for ch in CHANNELS:
        cols = channel_columns(ch)
        if cols[0] in columns:
            idx = [columns.index(c) for c in cols]
            kw[ch] = data[:, idx] if ch in TRIADS else data[:, idx[0]]
    return Recording(t, meta=meta, **kw)


def _load_npz(path: Path) -> Recording:
    try:
        with np.load(path, allow_pickle=False) as z:
            files = set(z.files)
            if "t" not in files:
                raise DataFormatError(
                    "the array t (time, s) is missing", ru="нет массива t (время, с)", path=path
                )
            unknown = files - set(CHANNELS) - {"t", "meta"}
            if unknown:
                raise DataFormatError(
                    f"unknown array(s) {', '.join(sorted(unknown))}",
                    ru=f"неизвестные массивы {', '.join(sorted(unknown))}",
                    path=path,
                )
            meta = json.loads(str(z["meta"])) if "meta" in files else {}
            kw = {c: z[c] for c in CHANNELS if c in files}
            t = z["t"]
    except DataFormatError:
        raise
    except Exception as exc:  # zipfile, pickle refusal, truncated archive, bad JSON
        raise DataFormatError(
            f"not a readable .npz recording ({exc.__class__.__name__}: {exc})",
            ru=f"это не читаемая запись .npz ({exc.__class__.__name__}: {exc})",
            path=path,
        ) from None
    return Recording(t, meta=meta, **kw)


class RecordingWriter:
    """Write a CSV recording as samples arrive, finished atomically.

    Rows go to ``<path>.part`` and are flushed every ``flush_every`` rows, so a crash
    keeps what was recorded; ``close()`` renames the file into place. Use as a context
    manager: on an exception (Ctrl-C included) the rows so far are still finished.
    """

    def __init__(
        self, path: str | os.PathLike, channels: list[str], meta: dict, flush_every: int = 100
    ):
        self.path = Path(path)
        kind = _kind(self.path)
        if kind == "npz":
            raise DataFormatError(
                "streaming writes need .csv or .csv.gz",
                ru="потоковая запись возможна только в .csv или .csv.gz",
                path=self.path,
            )
        self.channels = [c for c in CHANNELS if c in channels]
        self.columns = ["t"] + [c for ch in self.channels for c in channel_columns(ch)]
        self.part = self.path.with_name(self.path.name + ".part")
        opener = gzip.open if kind == "csv.gz" else open
        self._fh = opener(self.part, "wt", encoding="utf-8", newline="\n")
        self.meta = dict(meta)
        self._fh.write(header_text(self.columns, meta))
        self._pending = 0
        self.flush_every = flush_every
        self.rows = 0

    def write(self, t: float, **values) -> None:
        """Append one sample; triads as 3 numbers, scalars as one."""
        cells = [repr(float(t))]
        for ch in self.channels:
            v = values[ch]
            cells.extend(f"{float(x):.10g}" for x in (v if ch in TRIADS else [v]))
        self._fh.write(",".join(cells) + "\n")
        self.rows += 1
        self._pending += 1
        if self._pending >= self.flush_every:
            self.flush()

    def write_block(self, rec: Recording) -> None:
        """Append every sample of a Recording with the same channels."""
        rec.require(*self.channels)
        only = rec.replace(**{c: None for c in CHANNELS if c not in self.channels})
        np.savetxt(self._fh, only.as_table(), fmt="%.10g", delimiter=",")
        self.rows += len(rec)
        self.flush()

    def flush(self) -> None:
        self._fh.flush()
        self._pending = 0

    def close(self, meta: dict | None = None) -> Path:
        """Finish the file and move it into place; returns the final path.

        ``meta``: the metadata as known at the end (a source's drop counts, segments), written
        over the header's; the rows are copied once, line by line, to put it in front.
        """
        if not self._fh.closed:
            self._fh.close()
            if meta is not None and meta != self.meta:
                self._rewrite_header(meta)
            os.replace(self.part, self.path)
        return self.path

    def _rewrite_header(self, meta: dict) -> None:
        opener = gzip.open if _kind(self.path) == "csv.gz" else open
        fresh = self.part.with_name(self.part.name + "2")
        skip = header_text(self.columns, self.meta).count("\n")
        with opener(self.part, "rt", encoding="utf-8", newline="\n") as src:
            with opener(fresh, "wt", encoding="utf-8", newline="\n") as dst:
                dst.write(header_text(self.columns, meta))
                for k, row in enumerate(src):
                    if k >= skip:
                        dst.write(row)
        os.replace(fresh, self.part)
        self.meta = dict(meta)

    def __enter__(self) -> RecordingWriter:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
