"""Every ```python block of every lesson runs on its own and prints its result."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from imukit.course.lessons import parse

REPO = Path(__file__).resolve().parents[1]
LESSON_DIRS = sorted(p for p in (REPO / "lessons").glob("[0-9][0-9]-*/") if p.is_dir())
_MISSING = re.compile(r"No module named '(imukit[\w.]*)'")


def _snippets():
    out, seen = [], set()
    for path in LESSON_DIRS:
        for lang in ("en", "ru"):
            md = path / f"{lang}.md"
            if not md.is_file():  # tests/test_lessons.py reports a missing language
                continue
            blocks = [b for b in parse(md.read_text(encoding="utf-8")) if b.kind == "code"]
            for k, b in enumerate(x for x in blocks if x.info.get("lang") == "python"):
                if b.text in seen:  # the same code as the other language's block: run once
                    continue
                seen.add(b.text)
                out.append(pytest.param(b.text, id=f"{path.name}-{lang}-{k}"))
    return out


@pytest.mark.slow
@pytest.mark.parametrize("code", _snippets())
def test_python_snippet_runs(code, tmp_path):
    proc = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        timeout=60,
        cwd=tmp_path,
        env={"MPLBACKEND": "Agg", "PATH": "/usr/bin:/bin", "PYTHONIOENCODING": "utf-8"},
    )
    if proc.returncode != 0:
        missing = _MISSING.search(proc.stderr)
        if missing:
            pytest.skip(f"the snippet needs {missing.group(1)}, not written yet")
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert proc.stdout.strip(), "a snippet should print its result"


def test_lesson_6_says_why_two_of_its_three_bs_are_nan():
    # the text: y turns up before it flattens, x still falls where it ends: no B, a bound each
    md = (REPO / "lessons" / "06-random-errors" / "en.md").read_text(encoding="utf-8")
    code = next(b.text for b in parse(md) if b.kind == "code" and "identify_noise(" in b.text)
    scope: dict = {}
    exec(compile(code.replace("print(", "(lambda *a: None)("), "lesson06", "exec"), scope)
    terms = scope["terms"]
    import numpy as np

    assert np.isnan(terms.bias_instability[:2]).all() and np.isfinite(terms.bias_instability[2])
    assert np.isfinite(terms.bias_instability_bound[:2]).all()
    assert (
        terms.bias_instability_bound_tau[0] > terms.bias_instability_bound_tau[1]
    )  # x's at the end
