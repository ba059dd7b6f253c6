"""Every reading command on every committed data file, phone export and re-saved dialect, as a
new user runs them: each either works or refuses in one line (en and ru) with a non-zero exit;
a bug is a traceback here (IMUKIT_DEBUG=1 lets it through), never a silent pass.

The same sweep over ../shared/realdata (1440 runs, also the large BROAD trials) found the
magnetometer fit allocating 22 GB; it is run by hand, not here (minutes, not seconds)."""

from __future__ import annotations

import zipfile
from pathlib import Path

import pytest
from resave import write_dialects

DATA = Path(__file__).parent / "data"
PHONES = DATA / "phones"

ALL = {
    "info": lambda f, o: ["info", f],
    "plot": lambda f, o: ["plot", f, "--save", o / "p.png"],
    "cal-accel": lambda f, o: ["calibrate", "accel", f, "-o", o / "a.json"],
    "cal-gyro": lambda f, o: ["calibrate", "gyro", f, "-o", o / "g.json"],
    "cal-mag": lambda f, o: ["calibrate", "mag", f, "-o", o / "m.json"],
    "allan": lambda f, o: ["allan", f],
    "drift": lambda f, o: ["drift", f],
    "altitude": lambda f, o: ["altitude", f],
    "fuse": lambda f, o: ["fuse", f],
    "import": lambda f, o: ["import", f, "-o", o / "i.csv"],
}
SOME = ("info", "cal-accel", "fuse", "import")  # the ones that read differently


def _check(run_cli, args):
    code, out, err = run_cli(*args, "--lang", "en", env={"IMUKIT_DEBUG": "1"})
    if code == 0:
        return "ok"
    lines = err.strip().splitlines()
    assert code != 0 and lines and lines[-1].startswith("imukit: error: "), (args, err)
    assert sum(ln.startswith("imukit: error") for ln in lines) == 1, (args, err)
    code_ru, _, err_ru = run_cli(*args, "--lang", "ru", env={"IMUKIT_DEBUG": "1"})
    assert code_ru == code and err_ru.strip().splitlines()[-1].startswith("imukit: ошибка: "), (
        args,
        err_ru,
    )
    return "refused"


@pytest.mark.slow
@pytest.mark.sweep  # about 80 s: run with `pytest -m sweep`
def test_every_reading_command_works_or_refuses_in_one_line(tmp_path, run_cli):
    zipped = tmp_path / "export.zip"
    with zipfile.ZipFile(zipped, "w") as zf:
        for f in (PHONES / "samsung_a520f_sensorlogger").glob("*.csv"):
            zf.write(f, f"2023-03-17_15-50-47/{f.name}")
    phone = [PHONES / "samsung_a520f_sensorlogger", PHONES / "iphone12pro_sensorlogger", zipped]
    phone += sorted(PHONES.rglob("*.csv"))
    data = [
        p
        for p in sorted(DATA.rglob("*"))
        if p.is_file() and p.name not in ("SOURCE.txt", "README.md") and PHONES not in p.parents
    ]
    six = tmp_path / "six.csv"
    assert run_cli("simulate", "six_position", "-o", six, "--seed", "1")[0] == 0
    from imukit.io.reader import load

    (tmp_path / "d").mkdir()
    dialects = sorted(write_dialects(load(six), tmp_path / "d").values())
    done = {}
    for files, cmds in ((phone, ALL), (data, SOME), (dialects, SOME)):
        for f in files:
            for name in cmds:
                done[(f.name, name)] = _check(run_cli, ALL[name](f, tmp_path))
    # what must work: the phone exports read by every command; every re-saved dialect
    for name in ("info", "plot", "allan", "fuse", "import"):
        assert done[("samsung_a520f_sensorlogger", name)] == "ok", name
        assert done[("export.zip", name)] == "ok", name
    assert done[("iphone12pro_sensorlogger", "altitude")] == "ok"
    assert all(done[(f.name, c)] == "ok" for f in dialects for c in ("info", "cal-accel", "import"))
