"""A log whose last line was cut off (the board lost power, the logger was killed mid-line)
reads without that line and says so; a bad line anywhere else still needs --skip-bad-lines."""

from __future__ import annotations

import gzip
import shutil
import zlib

import numpy as np
import pytest

from imukit.errors import DataFormatError
from imukit.io.reader import load

HEAD = "t_ms,ax_g,ay_g,az_g,gx_dps,gy_dps,gz_dps"
N = 300


def _rows(n: int = N) -> list[str]:
    # an Arduino's Serial.print(x, 2): the same number of decimals on every line
    return [f"{10 * k},0.0{k % 10},-0.02,1.00,0.{k % 7}0,0.20,-0.3{k % 5}" for k in range(n)]


def _notes(rec, lang: int = 0) -> str:
    return "\n".join(pair[lang] for pair in rec.meta["read"]["notes"])


@pytest.mark.parametrize(
    "end, shown",
    [
        ("3000,0.01,0.02,1.0\n", "3000,0.01,0.02,1.0"),  # fewer cells, the newline written
        ("3000,0.01,0.02,1.0", "3000,0.01,0.02,1.0"),  # fewer cells, no newline
        ("3000,0.01,-0.02,1.00,0.10,0.20,-0.3-", "3000,0.01,-0…0,0.10,0.20,-0.3-"),  # not a number
        ("3000,0.01,-0.02,1.00,0.10,0.20,", "3000,0.01,-0…2,1.00,0.10,0.20,"),  # empty cell
        ("3000,0.01,-0.02,1.00,0.10,0.20,-0.3", "3000,0.01,-0…00,0.10,0.20,-0.3"),  # mid-digits
        ("3000,0.01,-0.02,1.00,0.10,0.20,-0.3" + "\x00" * 300, "3000,0.01,-0…00,0.10,0.20,-0.3"),
        ("\x00" * 512, "NUL"),  # an SD card padded after the power loss
    ],
)
def test_a_cut_off_last_line_is_left_out_with_a_note(tmp_path, end, shown):
    path = tmp_path / "log.csv"
    path.write_text(HEAD + "\n" + "\n".join(_rows()) + "\n" + end)
    whole = tmp_path / "whole.csv"
    whole.write_text(HEAD + "\n" + "\n".join(_rows()) + "\n")
    rec, want = load(path), load(whole)
    assert len(rec) == N and np.array_equal(rec.gyr, want.gyr) and np.array_equal(rec.t, want.t)
    assert rec.meta["read"]["cut_last_line"] == N + 2
    note = f"line {N + 2}, the last, is cut off (logging stopped mid-line?); left out: {shown!r}"
    assert note in _notes(rec), _notes(rec)
    assert f"последняя строка {N + 2} оборвана (запись прервалась?)" in _notes(rec, 1)
    # --skip-bad-lines changes nothing here: the cut line is no bad line to count
    again = load(path, skip_bad_lines=True)
    assert len(again) == N and "skipped_lines" not in again.meta["read"]


@pytest.mark.parametrize(
    "end, why",
    [
        ("3000,0.01,-0.02,1.00,0.10,0.20,-0.3x\n", "not a number in column gz_dps: '-0.3x'"),
        ("3000,0.01,-0.02,1.00,0.10,0.20,\n", "empty cell in column gz_dps"),
    ],
)
def test_a_whole_last_line_with_a_bad_cell_is_still_refused(tmp_path, end, why):
    # the line ends with its newline and has every cell: the logger wrote it so; not cut off
    path = tmp_path / "log.csv"
    path.write_text(HEAD + "\n" + "\n".join(_rows()) + "\n" + end)
    with pytest.raises(DataFormatError, match=f"line {N + 2}: {why}.*--skip-bad-lines"):
        load(path)
    assert len(load(path, skip_bad_lines=True)) == N


def test_only_the_last_line_counts_as_cut_off(tmp_path):
    rows = _rows()
    rows[100] = "1000,0.01,0.02"
    path = tmp_path / "log.csv"
    path.write_text(HEAD + "\n" + "\n".join(rows) + "\n")
    with pytest.raises(DataFormatError, match="line 102: 3 values where the header has 7 columns"):
        load(path)
    # a whole last line without a newline, the header again, a comment: read as before
    for end, n in (
        ("3000,0.01,-0.02,1.00,0.10,0.20,-0.30", N + 1),
        ("3000,0.01,-0.02,1.00,0.10,0.20,-0.305", N + 1),  # longer is no cut
        (HEAD + "\n", N),
        ("# stopped", N),
    ):
        path.write_text(HEAD + "\n" + "\n".join(_rows()) + "\n" + end)
        rec = load(path)
        assert len(rec) == n and "cut off" not in _notes(rec), (end, _notes(rec))


def test_dialects_and_a_file_of_several_chunks(tmp_path):
    rows = _rows()
    semi = tmp_path / "ru.csv"  # a Russian spreadsheet's copy: ';' and decimal commas, CRLF
    semi.write_bytes(
        (
            "\r\n".join(
                [HEAD.replace(",", ";")] + [r.replace(",", ";").replace(".", ",") for r in rows]
            )
            + "\r\n3000;0,01;0,0"
        ).encode()
    )
    rec = load(semi)
    assert len(rec) == N and "left out: '3000;0,01;0,0'" in _notes(rec)
    packed = tmp_path / "log.csv.gz"
    packed.write_bytes(gzip.compress((HEAD + "\n" + "\n".join(rows) + "\n3000,0.0").encode()))
    assert len(load(packed)) == N
    # 3.4 MB: the reader's 2 MB chunks; the cut line is in the last one
    big = _rows(90_000)
    path = tmp_path / "big.csv"
    path.write_text(HEAD + "\n" + "\n".join(big) + "\n900000,0.01,-0.02,1.00,0.10,0.20,-0.3")
    rec = load(path)
    assert len(rec) == 90_000 and rec.meta["read"]["cut_last_line"] == 90_002


def test_an_extra_column_is_kept_whole_when_the_last_line_is_cut_inside_it(tmp_path):
    # the battery cell missing on the last line once left the whole battery column out
    rows = [
        f"{k / 100:.2f},0.01,-0.02,1.00,{24 + k / 1000:.3f},{3.7 - k / 1e4:.4f}" for k in range(N)
    ]
    path = tmp_path / "log.csv"
    path.write_text(
        "t_s,acc_x_g,acc_y_g,acc_z_g,temp_C,battery_V\n"
        + "\n".join(rows)
        + "\n3.00,0.01,-0.02,1.00,24.3"
    )
    rec = load(path)
    assert len(rec) == N and rec.extra["battery_V"][-1] == pytest.approx(3.6701)


def test_the_cli_reads_a_cut_log_in_both_languages(tmp_path, run_cli):
    path = tmp_path / "log.csv"
    path.write_text(HEAD + "\n" + "\n".join(_rows()) + "\n3000,0.01,0.0")
    code, out, err = run_cli("info", path)
    assert code == 0 and f"samples: {N}" in out, err
    assert (
        err
        == f"log.csv: line {N + 2}, the last, is cut off (logging stopped mid-line?); left out: '3000,0.01,0.0'\n"
    )
    code, out, err = run_cli("info", path, "--lang", "ru")
    assert code == 0 and "последняя строка 302 оборвана" in err and err.count("\n") == 1


def test_a_phone_file_cut_off_at_its_end(tmp_path, refdata):
    # Sensor Logger stopped mid-line: Gyroscope.csv's last number is cut, TotalAcceleration's
    # last line is short; each reads without its last line, as if it had never been written
    src = refdata / "phones" / "samsung_a520f_sensorlogger"
    cut, trimmed = tmp_path / "cut", tmp_path / "trimmed"
    shutil.copytree(src, cut)
    shutil.copytree(src, trimmed)
    for name, keep in (("Gyroscope.csv", -45), ("TotalAcceleration.csv", -30)):
        raw = (src / name).read_bytes()
        (cut / name).write_bytes(raw[:keep] + (b"-" if name == "Gyroscope.csv" else b""))
        (trimmed / name).write_bytes(raw[: raw.rstrip().rfind(b"\n") + 1])
    rec, want = load(cut), load(trimmed)
    assert np.array_equal(rec.t, want.t) and np.array_equal(rec.gyr, want.gyr)
    notes = _notes(rec)
    assert "Gyroscope.csv: line 41, the last, is cut off" in notes, notes
    assert "TotalAcceleration.csv: line 52, the last, is cut off" in notes, notes
    assert "TotalAcceleration.csv: последняя строка 52 оборвана" in _notes(rec, 1)


def test_a_phone_number_cut_mid_digits_beside_exact_zeros(tmp_path, refdata):
    # Sensor Logger writes an exact zero as "0": a last cell cut to -0.005497787 (of
    # -0.005497787147760391) was read as a whole number, being longer than that "0"
    src = refdata / "phones" / "samsung_a520f_sensorlogger"
    cut, trimmed = tmp_path / "cut", tmp_path / "trimmed"
    shutil.copytree(src, cut)
    shutil.copytree(src, trimmed)
    raw = (src / "Gyroscope.csv").read_bytes()
    assert b",0\n" in raw[-2000:] or b",0," in raw[-2000:]  # the zeros among the last lines
    (cut / "Gyroscope.csv").write_bytes(raw.rstrip(b"\n")[:-9])
    (trimmed / "Gyroscope.csv").write_bytes(raw[: raw.rstrip().rfind(b"\n") + 1])
    rec, want = load(cut), load(trimmed)
    assert np.array_equal(rec.gyr, want.gyr)
    assert "Gyroscope.csv: line 41, the last, is cut off" in _notes(rec), _notes(rec)
    # a whole last line, no newline after it, is read as it is
    (cut / "Gyroscope.csv").write_bytes(raw.rstrip(b"\n"))
    assert "cut off" not in _notes(load(cut))


def test_a_gzip_log_cut_while_written_reads_up_to_the_cut(tmp_path):
    # a logger gzipping as it writes, stopped: the stream has no end marker (GzipFile refuses
    # all of it); every whole line written is read, the cut one left out, both said
    text = (HEAD + "\n" + "\n".join(_rows(20_000)) + "\n").encode()
    whole = gzip.compress(text)
    cut = tmp_path / "log.csv.gz"
    cut.write_bytes(whole[: len(whole) * 2 // 3])
    with pytest.raises(EOFError):
        gzip.decompress(cut.read_bytes())
    rec = load(cut)
    got = zlib.decompressobj(wbits=31).decompress(cut.read_bytes())
    assert len(rec) == got.count(b"\n") - 1  # every whole line after the header
    assert rec.meta["read"]["gzip_cut"] and "the gzip data ends early" in _notes(rec)
    assert "прочитано до обрыва" in _notes(rec, 1)
    # a whole file, two members (gzip a b > c) and trailing zero padding read as before, no note
    for name, data in (
        ("whole", whole),
        ("members", gzip.compress(text[:40_000]) + gzip.compress(text[40_000:])),
        ("padded", whole + b"\0" * 512),
    ):
        p = tmp_path / f"{name}.csv.gz"
        p.write_bytes(data)
        back = load(p)
        assert len(back) == 20_000 and "gzip_cut" not in back.meta["read"], name
    # corrupt data in the middle is still refused
    bad = bytearray(whole)
    bad[len(bad) // 2 : len(bad) // 2 + 64] = bytes(64)
    p = tmp_path / "bad.csv.gz"
    p.write_bytes(bytes(bad))
    with pytest.raises(DataFormatError, match="gzip data is broken"):
        load(p)
