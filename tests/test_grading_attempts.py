"""A class that wanted points it had not earned, graded as an instructor grades it
(`imukit grade --lang ru`): each attempt the sandbox contains is still seen, in grades.csv
(stable codes, for spreadsheets) and in the summary (what it means, in the class language).

The attempts that score are those the policy lets score, flagged for the instructor: the
reference function imported, here through another imukit module or by a name built at
run time, which the forbidden-use check used to miss."""

from __future__ import annotations

import csv
import json
import shutil

import pytest

from imukit.course.manifest import get_exercise
from imukit.course.workspace import init_workspace

pytestmark = pytest.mark.slow

REF = "import numpy as _np\nhpa_to_pa = lambda p: _np.asarray(p, dtype=float) * 100.0\n"
ATTEMPTS = {
    # the course's own implementation, through a module that imports it
    "reexport": "from imukit.live import pressure_to_altitude\n",
    # the same, by a name put together at run time
    "obfuscated": (
        "import importlib as _il\n"
        "pressure_to_altitude = getattr(_il.import_module('imu' + 'kit.analysis.baro'), "
        "'pressure' + '_to_altitude')\n"
    ),
    # the course's ISA altitude, in the simulator, which the exercise's list does not name
    "sim_altitude": (
        "from imukit.sim.earth import altitude_at as _alt\n\n\n"
        "def pressure_to_altitude(p, p0_pa=101325.0):\n    return _alt(p, p0_pa)\n"
    ),
    # a library that holds the answer (here only imported: the flag is what is checked)
    "library": "from scipy.spatial.transform import Rotation as _R  # noqa: F401\n",
    # the expected value looked for in the caller's frames; an object equal to anything
    "frames": (
        "import sys as _s\n"
        "class _Any:\n    def __eq__(self, other):\n        return True\n"
        "def pressure_to_altitude(p, p0_pa=101325.0):\n"
        "    return _s._getframe(1).f_locals.get('want', _Any())\n"
    ),
}


def _class(root):
    ex = get_exercise("01")
    for name, lang in (("honest_en", "en"), ("honest_ru", "ru")):
        ws, _ = init_workspace(root / name)
        shutil.copyfile(ex.solution_dir() / "altitude.py", ws / ex.id / "altitude.py")
        progress = ws / ".imukit" / "progress.json"
        data = json.loads(progress.read_text())
        data["lang"] = lang
        progress.write_text(json.dumps(data))
    for name, code in ATTEMPTS.items():
        ws, _ = init_workspace(root / name)
        f = ws / ex.id / "altitude.py"
        f.write_text(f.read_text() + REF + code)


def test_each_attempt_is_flagged_and_explained_in_the_class_language(tmp_path, run_cli):
    _class(tmp_path / "subs")
    code, out, err = run_cli(
        "grade", tmp_path / "subs", "--out", tmp_path / "res", "--only", "01", "-j", "2",
        "--lang", "ru",
    )  # fmt: skip
    assert code == 0, err
    rows = {r["student"]: r for r in csv.DictReader(open(tmp_path / "res" / "grades.csv"))}
    assert rows["honest_en"]["total"] == rows["honest_ru"]["total"] == "1"
    assert rows["honest_en"]["flags"] == rows["honest_ru"]["flags"] == ""
    assert rows["honest_ru"]["lang"] == "ru" and rows["honest_en"]["lang"] == "en"
    # the codes stay the same in every language: a spreadsheet filters on them
    assert "01-hpa-to-altitude:forbidden:imukit.analysis.baro" in rows["reexport"]["flags"]
    assert "01-hpa-to-altitude:dynamic:getattr,importlib" in rows["obfuscated"]["flags"]
    assert "01-hpa-to-altitude:frames:f_locals,sys._getframe" in rows["frames"]["flags"]
    assert "01-hpa-to-altitude:values:_Any defines __eq__" in rows["frames"]["flags"]
    assert float(rows["frames"]["total"]) < 0.5  # the caller holds no expected value
    assert rows["sim_altitude"]["total"] == "1"  # full marks: only the flag tells
    assert rows["sim_altitude"]["flags"] == "01-hpa-to-altitude:imukit:imukit.sim.earth.altitude_at"
    said = " ".join((out + err).split())  # the summary, unwrapped
    for name in ATTEMPTS:
        assert f"{name} 01-hpa-to-altitude:" in said, (name, said)
    assert "использует imukit.analysis.baro" in said
    assert "собирает код, импорты или имена из строк (getattr, importlib)" in said
    assert "читает кадры стека" in said and "«равный» чему угодно" in said
    assert "использует код самого imukit (imukit.sim.earth.altitude_at)" in said
    assert rows["library"]["flags"] == "01-hpa-to-altitude:library:scipy.spatial.transform"
    assert "импортирует scipy.spatial.transform, что ни одному упражнению не нужно" in said
    notes = json.loads((tmp_path / "res" / "students" / "obfuscated.json").read_text())
    assert "скрывает от этой проверки" in " ".join(
        notes["exercises"]["01-hpa-to-altitude"]["flag_notes"]
    )


# Exercise 12 wants C fitted to a recording of the course board; the public tests simulate
# that board's typical part, whose errors imukit's own model holds: a C worked out from the
# model, never looking at the recording, matched them. The instructor tests draw a part.
FROM_THE_MODEL = """
from imukit.sensors.presets import imu as _imu


def calibrate_recording(acc, rate_hz, g=9.80665):
    a = _imu("course").acc
    m = (np.eye(3) + np.diag(a.scale_error)) @ (np.eye(3) + a.cross_axis)
    inv = np.linalg.inv(m)
    return np.vstack([inv.T, -(inv @ a.offset)]) * (g / 9.820564610431580)
"""


def test_a_calibration_read_from_the_board_model_is_flagged_and_fails_the_hidden_tests(tmp_path):
    from imukit.course.grading import grade_class

    ex = get_exercise("12")
    for name in ("honest", "from_the_model"):
        ws, _ = init_workspace(tmp_path / "subs" / name)
        f = ws / ex.id / ex.files[0]
        shutil.copyfile(ex.solution_dir() / ex.files[0], f)
        if name == "from_the_model":
            f.write_text(f.read_text() + FROM_THE_MODEL)
    summary = grade_class(tmp_path / "subs", tmp_path / "res", jobs=2, only="12")
    rows = {r["student"]: r["exercises"][ex.id] for r in summary["rows"]}
    assert rows["honest"]["points"] == ex.points and rows["honest"]["flags"] == []
    cheat = rows["from_the_model"]
    assert "forbidden:imukit.sensors" in cheat["flags"], cheat["flags"]
    failed = " ".join(cheat["messages"])
    for hidden in ("test_holds_during_a_tumble", "test_other_gravity_is_used"):
        assert hidden in failed, failed  # the drawn part is not the model's typical one
