"""dev check --mutants: every plausible wrong solution fails both the public and the instructor tests."""

import dataclasses
import shutil
from collections import Counter

import pytest

from imukit.course.manifest import get_exercise, list_exercises
from imukit.course.mutants import Mutant, check_mutants, judge, load_mutants

# The kinds of mistake the course's mutant set must cover (issue: exercises whose public tests
# catch wrong answers).
REQUIRED = {
    "03": "ignored-step",
    "05": "ignored-step",
    "07": "ignored-g",
    "09": "one-cluster-too-few",
    "10": "ignored-s0",
    "12": "no-missing-face-error",
    "14": "ignored-t-ref-compensate",
    "17": "one-sample-lag",
    "18": "no-normalisation",
}


def test_every_exercise_has_mutants_that_apply_to_its_solution():
    names = {}
    for ex in list_exercises():
        found, problems = load_mutants(ex)
        assert not problems, problems
        assert len(found) >= 2, ex.id
        names[ex.id[:2]] = {m.name for m in found}
    for num, name in REQUIRED.items():
        assert name in names[num], (num, name)
    kinds = {m.kind for ex in list_exercises() for m in load_mutants(ex)[0]}
    for kind in (
        "off-by-one",
        "one-sample lag",
        "ignored parameter",
        "wrong sign",
        "degrees for radians",
        "left rectangle for trapezoid",
        "missing normalisation",
    ):
        assert kind in kinds, kind


def test_a_mutant_that_changes_nothing_survives_and_is_reported():
    # the check itself must be able to fail: a "mutant" equal to the solution passes every test
    ex = get_exercise("17")
    m = Mutant(
        ex,
        "identity",
        "none",
        "no change",
        "без изменений",
        "import numpy as np",
        "import numpy as np",
    )
    v = judge(m)
    assert not v.public_fails and not v.hidden_fails and not v.caught


def test_a_stale_mutant_is_reported(tmp_path):
    ex = get_exercise("08")
    copy = tmp_path / ex.id
    shutil.copytree(ex.path, copy)
    (copy / "mutants.toml").write_text(
        '[[mutant]]\nname = "gone"\nkind = "x"\nen = "x"\nru = "x"\nold = "no such text"\nnew = ""\n',
        encoding="utf-8",
    )
    found, problems = load_mutants(dataclasses.replace(ex, path=copy))
    assert not found and "occurs 0 times" in problems[0]


def _one_of_each_exercise_and_kind() -> list[Mutant]:
    """A mutant of every exercise, of the rarest kind not yet taken, and then one of each kind
    still missing: 19 of the 54, the default run's share of the sweep below."""
    every = [m for ex in list_exercises() for m in load_mutants(ex)[0]]
    spread = Counter(m.kind for m in every)
    chosen, kinds = [], set()
    for ex in list_exercises():
        m = min(load_mutants(ex)[0], key=lambda m: (m.kind in kinds, spread[m.kind]))
        chosen.append(m)
        kinds.add(m.kind)
    for m in every:
        if m.kind not in kinds:
            chosen.append(m)
            kinds.add(m.kind)
    return chosen


@pytest.mark.slow
def test_a_mutant_of_every_exercise_and_every_kind_fails_public_and_instructor_tests(
    monkeypatch,
):
    # check_mutants as `dev check --mutants` runs it, on the representative set; the whole
    # set (54 mutants, 26 s) is the sweep's: test_every_mutant_fails_public_and_instructor_tests
    from imukit.course import mutants

    chosen = _one_of_each_exercise_and_kind()
    assert {m.exercise.id for m in chosen} == {ex.id for ex in list_exercises()}
    every = [m for ex in list_exercises() for m in load_mutants(ex)[0]]
    assert {m.kind for m in chosen} == {m.kind for m in every}
    monkeypatch.setattr(
        mutants,
        "load_mutants",
        lambda ex: ([m for m in load_mutants(ex)[0] if m in chosen], []),
    )
    verdicts, problems = check_mutants(jobs=2)
    assert not problems, "\n".join(problems)
    assert sorted(v.mutant.name for v in verdicts) == sorted(m.name for m in chosen)
    assert all(v.caught for v in verdicts)


@pytest.mark.sweep
def test_every_mutant_fails_public_and_instructor_tests():
    verdicts, problems = check_mutants(jobs=2)
    assert not problems, "\n".join(problems)
    assert len(verdicts) >= 50 and all(v.caught for v in verdicts)


def test_a_mutant_runs_in_a_locked_folder_that_a_killed_run_leaves_to_the_next(monkeypatch):
    # judge's folder carries the grading's lock (worker.owned_tempdir): a run killed mid-judge
    # (Ctrl-C twice, a timeout) left imukit-mutant-* behind in /tmp for good; now the next run's
    # sweep removes it, and a folder in use is never touched
    import fcntl
    import os
    import subprocess
    import tempfile
    from pathlib import Path

    from imukit.course import mutants
    from imukit.course.worker import OWNER, sweep

    seen = {}

    def fake_run(cmd, cwd, **kw):
        root = Path(cwd)
        fd = os.open(root / OWNER, os.O_RDONLY)
        try:
            with pytest.raises(OSError):
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)  # held by judge while it runs
        finally:
            os.close(fd)
        seen["root"] = root
        assert str(root) not in sweep("imukit-mutant*")  # in use: left alone
        return subprocess.CompletedProcess(cmd, 1, "1 failed", "")

    monkeypatch.setattr(mutants.subprocess, "run", fake_run)
    ex = get_exercise("17")
    m = Mutant(ex, "x", "none", "x", "x", "import numpy as np", "import numpy as np")
    judge(m)
    assert not seen["root"].exists()
    # a folder left by a killed run (its lock not held) is removed by the next one
    left = Path(tempfile.mkdtemp(prefix="imukit-mutant-99-"))
    (left / OWNER).write_text("")
    judge(m)
    assert not left.exists()
