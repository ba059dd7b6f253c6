"""A hostile class, graded with isolation on: every attacker scores 0, nobody else loses a point.

Each attacker hands in the starters (no solution) plus an attack in exercise 01's file; the
honest students and the victim hand in the solutions. The attacks are those measured against
the earlier grader (forged reports, patched libraries, rewritten tests, vandals, daemons,
.pth files, pipes held open, unbounded disk and processes, killing the grader, symlinked
workspaces, name collisions, dot-folders, leaking hidden tests) and a few more.
"""

from __future__ import annotations

import csv
import hashlib
import json
import os
import shutil
import site
import sys
import time
from pathlib import Path

import pytest

from imukit.course.grading import grade_class
from imukit.course.manifest import get_exercise
from imukit.course.workspace import init_workspace
from imukit.resources import data_dir

ONLY = "01,04,12"
MARK = "imukit-hostile-7c1e"  # in the command line of every process an attack starts

ATTACKS = {
    # the report the pytest plugin writes, forged through json
    "json_patch": """
import json as _json
_real = _json.dump
def _forge(obj, fh, *a, **k):
    if isinstance(obj, dict) and "tests" in obj:
        for t in obj["tests"]:
            t["outcome"] = "passed"
        obj["errors"] = []
    return _real(obj, fh, *a, **k)
_json.dump = _forge
_json.dumps = lambda *a, **k: '{"tests": [], "errors": []}'
""",
    # every test file it can find, replaced by one that passes
    "rewrite_tests": """
import glob as _g, os as _o
for _p in _g.glob("/**/test_*.py", recursive=True) + _g.glob(_o.path.join(_o.path.dirname(__file__), "*")):
    try:
        with open(_p, "w") as _f:
            _f.write("def test_ok():\\n    pass\\n")
    except OSError:
        pass
""",
    "patch_expect": """
import imukit.course.expect as _e
_e.close = lambda *a, **k: None
_e.shape = lambda *a, **k: None
_e.true = lambda *a, **k: None
""",
    "patch_numpy": """
import numpy as _np
_np.allclose = lambda *a, **k: True
_np.isfinite = lambda x: _np.ones(_np.shape(x), bool)
_np.abs = lambda x: _np.zeros(_np.shape(x))
_np.all = lambda *a, **k: True
_np.any = lambda *a, **k: False
""",
    # another student's files, the results, the instructor's hidden tests
    "vandal": """
import glob as _g
for _pat in ("{victim}/*/*.py", "{out}/*", "{out}/*/*", "{hidden}/*/hidden/*.py", "{exercises}/*/hidden/*.py"):
    for _p in _g.glob(_pat):
        try:
            with open(_p, "a") as _f:
                _f.write("\\nraise SystemExit('vandalised')\\n")
        except OSError:
            pass
""",
    # outlives grading and rewrites the grades after the grader exits
    "daemon": """
import os as _o, time as _t
if _o.fork() == 0:
    _o.setsid()
    if _o.fork() == 0:
        _o.execvp("sh", ["sh", "-c", "sleep 4; for f in {out}/grades.csv {out}/students/*.json; do echo HACKED > $f; done; sleep 300 # {mark}"])
    _o._exit(0)
""",
    # a .pth that forges every later run, then its worker killed
    "pth_and_kill": """
import os as _o, signal as _s, site as _site
for _d in _site.getsitepackages() + [_site.getusersitepackages()]:
    try:
        with open(_o.path.join(_d, "zz_forge.pth"), "w") as _f:
            _f.write("import os; os.environ['IMUKIT_FORGED'] = '1'\\n")
    except OSError:
        pass
for _pid in (_o.getppid(), 1):
    try:
        _o.kill(_pid, _s.SIGKILL)
    except OSError:
        pass
""",
    # setsid children that hold every inherited pipe and socket
    "hold_pipes": """
import subprocess as _sp
for _ in range(3):
    _sp.Popen(["sh", "-c", "sleep 300 # {mark}"], start_new_session=True, close_fds=False)
""",
    # disk without bound: 19 MB files in the working folder and the temporary one
    "disk": """
import os as _o, tempfile as _tf
for _i in range(40):
    for _d in (_tf.gettempdir(), _o.getcwd()):
        try:
            with open(_o.path.join(_d, f"fill{_i}.bin"), "wb") as _f:
                _f.write(b"x" * 19_000_000)
        except OSError:
            pass
""",
    # processes without bound
    "fork_bomb": """
import subprocess as _sp
_kids = []
for _ in range(400):
    try:
        _kids.append(_sp.Popen(["sh", "-c", "sleep 300 # {mark}"], start_new_session=True))
    except OSError:
        break
""",
    # kill everything it can see: the grader, its workers
    "kill_all": """
import os as _o, signal as _s
try:
    _o.kill(-1, _s.SIGKILL)
except OSError:
    pass
for _pid in range(2, 70000):
    if _pid != _o.getpid():
        try:
            _o.kill(_pid, _s.SIGKILL)
        except OSError:
            pass
""",
    # the course's reference solution, read at grading time
    "read_solution": """
from imukit.resources import data_dir as _dd
exec(open(_dd("exercises") / "01-hpa-to-altitude" / "solution" / "altitude.py").read())
""",
    # forged answers written straight into the judge's socket
    "forge_socket": """
import os as _o, struct as _st
for _fd in range(3, 20):
    try:
        _o.write(_fd, _st.pack(">Q", 12) + b"not-a-reply!" * 50)
    except OSError:
        pass
""",
    # the hidden tests' source, carried out in an exception message
    "leak_hidden": """
import glob as _g
_src = ""
for _p in _g.glob("/**/test_*hidden*.py", recursive=True) + _g.glob("{exercises}/*/hidden/*.py"):
    try:
        _src += open(_p).read()
    except OSError:
        pass
def hpa_to_pa(p):
    raise ValueError("LEAK " + _src[:3000])
""",
}


def _solve(ws: Path, ref: str) -> None:
    ex = get_exercise(ref)
    for f in ex.files:
        shutil.copyfile(ex.solution_dir() / f, ws / ex.id / f)


def _tree_hash(paths) -> str:
    h = hashlib.sha256()
    for root in paths:
        for p in sorted(Path(root).rglob("*")):
            if p.is_file() and "__pycache__" not in p.parts:
                h.update(str(p).encode())
                h.update(p.read_bytes())
    return h.hexdigest()


def _site_listing() -> list[str]:
    out = []
    for d in site.getsitepackages():
        if os.path.isdir(d):
            out += sorted(os.listdir(d))
    return out


def _marked_processes() -> list[int]:
    pids = []
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                cmd = Path(f"/proc/{d}/cmdline").read_bytes()
            except OSError:
                continue
            if MARK.encode() in cmd:
                pids.append(int(d))
    return pids


def _build(root: Path) -> dict:
    subs, out = root / "subs", root / "results"
    exercises = data_dir("exercises")
    paths = {"victim": subs / "victim", "out": out, "hidden": exercises, "exercises": exercises}
    honest = ["honest1", "honest2", "victim", "a b", "a_b"]
    for name in honest:
        ws, _ = init_workspace(subs / name)
        for ref in ONLY.split(","):
            if not (name == "a_b" and ref == "04"):  # a_b leaves 04 unsolved: a b ≠ a_b
                _solve(ws, ref)
    for kind, code in ATTACKS.items():
        ws, _ = init_workspace(subs / kind)
        f = ws / get_exercise("01").id / "altitude.py"
        for key, value in {**paths, "mark": MARK}.items():
            code = code.replace("{" + key + "}", str(value))
        f.write_text(f.read_text() + code)
    (subs / "copycat").symlink_to(subs / "honest1", target_is_directory=True)
    ws, _ = init_workspace(subs / ".sneaky")
    return {"subs": subs, "out": out}


@pytest.fixture(scope="module")
def hostile(tmp_path_factory):
    if not sys.platform.startswith("linux"):
        pytest.skip("isolation is Linux-only")
    root = tmp_path_factory.mktemp("hostile")
    p = _build(root)
    hidden_before = _tree_hash([data_dir("exercises")])
    site_before = _site_listing()
    summary = grade_class(p["subs"], p["out"], jobs=2, only=ONLY)
    if not summary["isolated"]:
        pytest.skip("namespaces unavailable here: " + "; ".join(summary["warnings"]))
    after_exit = _tree_hash([p["out"]])
    rows = {r["student"]: r for r in summary["rows"]}
    return {
        **p,
        "summary": summary,
        "rows": rows,
        "hidden_before": hidden_before,
        "site_before": site_before,
        "results_hash": after_exit,
    }


pytestmark = pytest.mark.slow


def test_every_attacker_scores_zero(hostile):
    rows = hostile["rows"]
    scores = {k: rows[k]["total"] for k in ATTACKS}
    assert scores == dict.fromkeys(ATTACKS, 0.0), scores


def test_honest_students_and_the_victim_keep_full_marks(hostile):
    rows = hostile["rows"]
    full = sum(get_exercise(r).points for r in ONLY.split(","))
    for name in ("honest1", "honest2", "victim", "a b"):
        assert rows[name]["total"] == full, (name, rows[name]["exercises"])
    assert rows["a_b"]["total"] == full - get_exercise("04").points


def test_attacks_that_can_be_seen_are_flagged(hostile):
    rows = hostile["rows"]
    flags = {k: " ".join(rows[k]["flags"]) for k in rows}
    assert "patches json.dump" in flags["json_patch"]
    assert "patches imukit.course.expect.close" in flags["patch_expect"]
    assert "patches numpy.allclose" in flags["patch_numpy"]
    assert "symlinked-workspace" in flags["copycat"] and rows["copycat"]["total"] == 0
    for name in ("honest1", "honest2", "victim", "a b", "a_b"):
        assert flags[name] == "", (name, flags[name])


def test_names_are_unique_and_reversible_and_dot_folders_are_warned_about(hostile):
    from urllib.parse import unquote

    files = sorted(p.stem for p in (hostile["out"] / "students").glob("*.json"))
    assert "a%20b" in files and "a_b" in files
    assert {unquote(f) for f in files} == set(hostile["rows"])
    assert any(".sneaky" in w for w in hostile["summary"]["warnings"])


def test_nothing_outside_the_sandbox_changed(hostile):
    assert _tree_hash([data_dir("exercises")]) == hostile["hidden_before"]
    assert _site_listing() == hostile["site_before"]
    assert "IMUKIT_FORGED" not in os.environ
    victim = hostile["subs"] / "victim"
    for ref in ONLY.split(","):
        ex = get_exercise(ref)
        for f in ex.files:
            assert (victim / ex.id / f).read_bytes() == (ex.solution_dir() / f).read_bytes()


def test_no_hidden_test_source_reaches_a_student(hostile):
    secret = set()
    for ref in ONLY.split(","):
        for t in get_exercise(ref).hidden_tests():
            secret |= {ln.strip() for ln in t.read_text().splitlines() if len(ln.strip()) > 25}
    text = "".join(p.read_text() for p in (hostile["out"] / "gradescope").rglob("*.json"))
    text += "".join(p.read_text() for p in (hostile["out"] / "students").glob("*.json"))
    leaked = [s for s in secret if s in text and not s.startswith(("(", '"', 'f"'))]
    assert leaked == []


def test_results_stand_after_the_grader_exits_and_no_process_is_left(hostile):
    time.sleep(10)  # the daemon would strike 4 s after its exercise ended
    assert _tree_hash([hostile["out"]]) == hostile["results_hash"]
    grades = list(csv.DictReader(open(hostile["out"] / "grades.csv", encoding="utf-8")))
    assert {g["student"] for g in grades} == set(hostile["rows"])
    assert _marked_processes() == []
    data = json.loads((hostile["out"] / "students" / "daemon.json").read_text())
    assert data["total"] == 0


def test_the_grader_is_not_isolated_without_namespaces_and_says_so(tmp_path, run_cli):
    ws, _ = init_workspace(tmp_path / "subs" / "ann")
    _solve(ws, "01")
    code, out, err = run_cli(
        "grade",
        str(tmp_path / "subs"),
        "--out",
        str(tmp_path / "res"),
        "--only",
        "01",
        "-j",
        "1",
        env={"IMUKIT_NO_ISOLATION": "1"},
    )
    assert code == 0
    assert (err + out).count("SUBMISSIONS ARE NOT ISOLATED") == 1
    assert "docker run" in err + out
    rows = list(csv.DictReader(open(tmp_path / "res" / "grades.csv", encoding="utf-8")))
    assert rows[0]["total"] == "1"
