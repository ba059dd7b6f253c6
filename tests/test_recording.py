"""Recording: file round trips, slicing, and every bad-file case of the contract."""

from __future__ import annotations

import gzip

import numpy as np
import pytest

from imukit.errors import DataFormatError
from imukit.io.reader import load
from imukit.recording import MAGIC, Recording, RecordingWriter


def make(n: int = 50, rate: float = 100.0) -> Recording:
    rng = np.random.default_rng(1)
    t = np.arange(n) / rate
    return Recording(
        t,
        acc=rng.normal(0, 1, (n, 3)) + [0, 0, 9.81],
        gyr=rng.normal(0, 0.01, (n, 3)),
        mag=rng.normal(20, 5, (n, 3)),
        pressure=101325 + rng.normal(0, 2, n),
        temp=25 + rng.normal(0, 0.1, n),
        meta={"sample_rate_hz": rate, "source": "test"},
    )


@pytest.mark.parametrize("suffix", [".csv", ".csv.gz", ".npz"])
def test_round_trip_keeps_every_channel_and_the_metadata(tmp_path, suffix):
    rec = make()
    path = rec.save(tmp_path / f"r{suffix}")
    back = load(path)
    assert back.channels == ["acc", "gyr", "mag", "pressure", "temp"]
    for name in ["t", *back.channels]:
        np.testing.assert_allclose(getattr(back, name), getattr(rec, name), rtol=1e-9, atol=1e-12)
    assert back.meta["source"] == "test"
    assert back.sample_rate == 100.0


def test_csv_is_readable_by_numpy_loadtxt(tmp_path):
    rec = make()
    path = rec.save(tmp_path / "r.csv")
    lines = path.read_text().splitlines()
    assert lines[0] == MAGIC
    table = np.loadtxt(path, comments="#", delimiter=",", skiprows=3)
    assert table.shape == (50, 12)


def test_subset_of_channels(tmp_path):
    rec = make().replace(mag=None, pressure=None, temp=None)
    back = load(rec.save(tmp_path / "r.csv"))
    assert back.channels == ["acc", "gyr"]
    assert back.mag is None


def test_between_slices_by_time():
    rec = make(100)
    part = rec.between(0.2, 0.5)
    assert part.t[0] == pytest.approx(0.2)
    assert part.t[-1] == pytest.approx(0.49)
    assert len(part) == 30
    np.testing.assert_array_equal(part.acc, rec.acc[20:50])


def test_sample_rate_from_time_when_metadata_lacks_it():
    rec = Recording(np.arange(10) * 0.004, acc=np.zeros((10, 3)))
    assert rec.sample_rate == pytest.approx(250.0)


def test_wrong_shape_is_refused():
    with pytest.raises(DataFormatError, match="shape"):
        Recording(np.arange(5.0), acc=np.zeros((5, 2)))


def test_require_names_the_missing_channel():
    with pytest.raises(DataFormatError, match="no mag channel"):
        make().replace(mag=None).require("mag")


def test_writer_keeps_rows_when_interrupted(tmp_path):
    path = tmp_path / "live.csv"
    with pytest.raises(KeyboardInterrupt):
        with RecordingWriter(path, ["acc"], {"source": "test"}) as w:
            for i in range(7):
                w.write(i * 0.01, acc=[0, 0, 9.8])
            raise KeyboardInterrupt
    back = load(path)
    assert len(back) == 7
    assert not (tmp_path / "live.csv.part").exists()


# --- bad files: each names the file, the line when there is one, and what is wrong ----------

HEADER = f"{MAGIC}\n# {{}}\n"

BAD = {
    "empty": ("", "empty"),
    "only-comments": (f"{MAGIC}\n# {{}}\n", "only comment lines"),
    "no-header": ("0.0,1,2,3\n0.1,1,2,3\n", "no header line: line 1 is numbers"),
    "missing-column": (HEADER + "t,acc_x,acc_y\n0,1,2\n", "line 3.*acc channel has no z column"),
    "missing-time": (HEADER + "acc_x,acc_y,acc_z\n1,2,3\n", "line 3.*no time column"),
    "non-numeric": (HEADER + "t,temp\n0,20\n0.1,warm\n", r"line 5.*not a number.*warm"),
    # not the last line: a cut-off last line is left out with a note (test_io_cut_end.py)
    "short-row": (
        HEADER + "t,temp\n0,20\n0.1\n0.2,20\n",
        r"line 5.*1 values where the header has 2",
    ),
    "nan": (
        HEADER + "t,temp\n0,20\n0.1,nan\n",
        r"line 5.*NaN or infinite value 'nan' in column temp",
    ),
    "inf": (
        HEADER + "t,temp\n0,20\n0.1,inf\n",
        r"line 5.*NaN or infinite value 'inf' in column temp",
    ),
    "time-back": (HEADER + "t,temp\n0,20\n0.2,20\n0.1,20\n", r"line 6.*time does not increase"),
    "time-repeat": (
        HEADER + "t,temp\n0,20\n0,20\n",
        r"line 5.*1 of 2 time stamps repeat the one before",
    ),
    "no-rows": (HEADER + "t,temp\n", "no data rows"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_csv_raises_data_format_error_naming_the_file(tmp_path, case):
    text, pattern = BAD[case]
    path = tmp_path / f"{case}.csv"
    path.write_text(text)
    with pytest.raises(DataFormatError, match=pattern) as info:
        load(path)
    assert str(path) in str(info.value)


def test_even_time_on_stamps_that_are_all_equal_is_refused_cleanly(tmp_path):
    path = tmp_path / "same.csv"
    path.write_text(BAD["time-repeat"][0])
    with pytest.raises(DataFormatError, match="sort the rows by the time column"):
        load(path, even_time=True)


def test_binary_garbage(tmp_path):
    path = tmp_path / "garbage.csv"
    path.write_bytes(bytes(range(256)) * 4)
    with pytest.raises(DataFormatError, match="binary"):
        load(path)


def test_invalid_utf8_is_read_as_cp1251_and_the_bad_cell_named(tmp_path):
    path = tmp_path / "latin.csv"
    path.write_bytes(b"t,temp\n0,20\n\xff\xfe,1\n")
    with pytest.raises(DataFormatError, match="line 3.*not a number in column t"):
        load(path)


def test_an_unknown_column_is_ignored_and_named(tmp_path):
    path = tmp_path / "speed.csv"
    path.write_text(HEADER + "t,acc_x,acc_y,acc_z,speed\n0,1,2,3,4\n0.1,1,2,3,4\n")
    rec = load(path)
    assert rec.channels == ["acc"] and rec.meta["read"]["ignored_columns"] == ["speed"]
    assert any("speed" in en for en, _ in rec.meta["read"]["notes"])


def test_broken_metadata_json_is_a_note_not_a_refusal(tmp_path):
    path = tmp_path / "bad-json.csv"
    path.write_text(f"{MAGIC}\n# {{not json\nt,temp\n0,1\n0.1,1\n")
    rec = load(path)
    assert any("not valid JSON" in en for en, _ in rec.meta["read"]["notes"])


def test_truncated_gzip(tmp_path):
    full = gzip.compress(
        (HEADER + "t,temp\n" + "".join(f"{i},{i}\n" for i in range(5000))).encode()
    )
    path = tmp_path / "cut.csv.gz"
    path.write_bytes(full[: len(full) // 2])
    rec = load(path)  # read up to the cut, and said (tests/test_io_cut_end.py)
    assert 0 < len(rec) < 5000 and rec.meta["read"]["gzip_cut"]
    path.write_bytes(full[:12])  # not even one line: nothing to read
    with pytest.raises(DataFormatError):
        load(path)


def test_a_csv_named_gz_is_read_by_its_content(tmp_path):
    path = tmp_path / "plain.csv.gz"
    path.write_text("t,temp\n0,1\n0.1,2\n")
    assert load(path).temp.tolist() == [1.0, 2.0]


def test_broken_npz(tmp_path):
    path = tmp_path / "broken.npz"
    path.write_bytes(b"PK\x03\x04 not really a zip")
    with pytest.raises(DataFormatError, match="npz"):
        load(path)


def test_missing_file_and_unknown_suffix(tmp_path):
    with pytest.raises(DataFormatError, match="no such file"):
        load(tmp_path / "nothing.csv")
    other = tmp_path / "data.txt"  # any name: the content decides
    other.write_text("t\tacc_x\tacc_y\tacc_z\n0\t0\t0\t9.8\n0.1\t0\t0\t9.8\n")
    assert load(other).acc.shape == (2, 3)


def test_header_without_magic_line_is_accepted(tmp_path):
    path = tmp_path / "plain.csv"
    path.write_text("t,acc_x,acc_y,acc_z\n0,0,0,9.8\n0.01,0,0,9.8\n")
    assert load(path).acc.shape == (2, 3)
