"""``imukit dev check``: prove that every exercise is sound (after rustlings' ``dev check``).

For each exercise: the starter fails its tests, the solution passes the public and the
instructor tests, every starter file has a TODO marker and a solution, hints exist in
both languages, and the solution does not import what the exercise forbids; with
``--mutants`` also no degenerate solution (every function returning 0, 1, zeros, ones, its
first argument, or raising ValueError: ``DEGENERATE``) passes any test.
"""

from __future__ import annotations

import os
import re
import shutil
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from imukit.course.grading import prepare_tests
from imukit.course.hints import load_hints
from imukit.course.manifest import ExerciseInfo, get_exercise, list_exercises
from imukit.course.scan import forbidden_uses, tampering
from imukit.course.worker import Worker, owned_tempdir, release
from imukit.course.workspace import init_workspace


def static_problems(ex: ExerciseInfo) -> list[str]:
    """What can be seen without running anything."""
    out = []
    for name in ex.files:
        s, sol = ex.starter_dir() / name, ex.solution_dir() / name
        if not s.is_file():
            out.append(f"{ex.id}: starter/{name} is missing")
        elif "TODO" not in s.read_text(encoding="utf-8"):
            out.append(f"{ex.id}: starter/{name} has no TODO marker")
        elif name == ex.files[0] and not _has_russian_docstring(s):
            out.append(
                f"{ex.id}: starter/{name} has no Russian paragraph in its module docstring; "
                "add one ('По-русски: ...') saying what to do"
            )
        if not sol.is_file():
            out.append(f"{ex.id}: solution/{name} is missing")
        elif tampering(sol):
            out.append(
                f"{ex.id}: solution/{name} uses grader internals {', '.join(tampering(sol))}"
            )
        elif forbidden_uses(sol, ex.forbidden):
            out.append(
                f"{ex.id}: solution/{name} uses forbidden {', '.join(forbidden_uses(sol, ex.forbidden))}"
            )
    if not ex.public_tests():
        out.append(f"{ex.id}: no public tests in tests/")
    if not ex.hidden_tests():
        out.append(f"{ex.id}: no instructor tests in hidden/")
    for lang in ("en", "ru"):
        p = ex.path / f"hints.{lang}.md"
        if not p.is_file():
            out.append(f"{ex.id}: hints.{lang}.md is missing")
            continue
        try:
            steps = load_hints(ex, lang)
        except Exception as exc:
            out.append(f"{ex.id}: hints.{lang}.md: {exc}")
            continue
        if len(steps) < 2:
            out.append(f"{ex.id}: hints.{lang}.md has {len(steps)} step; give at least 2")
    # Instructor tests too: their messages reach the students through the grading reports.
    for t in (*ex.public_tests(), *ex.hidden_tests()):
        for line in english_only_labels(t):
            out.append(
                f"{ex.id}: {t.parent.name}/{t.name}, line {line}: label the check as "
                "(English, Russian), so a Russian student reads it in Russian"
            )
    functions = _student_functions(ex)
    for t in (*ex.public_tests(), *ex.hidden_tests()):
        for line in borrowed_references(t, functions):
            out.append(
                f"{ex.id}: {t.parent.name}/{t.name}, line {line}: the expected value calls "
                "another student function; compute the reference in the test"
            )
    if ex.lesson < 0 or ex.points <= 0 or ex.timeout_s <= 0:
        out.append(f"{ex.id}: lesson, points and timeout must be positive")
    return out


def _has_russian_docstring(path: Path) -> bool:
    import ast

    try:
        doc = ast.get_docstring(ast.parse(Path(path).read_text(encoding="utf-8"))) or ""
    except (OSError, SyntaxError):
        return False
    return re.search("[\u0400-\u04ff]", doc) is not None


def english_only_labels(test_file: Path) -> list[int]:
    """Lines where a public test calls close/true/shape of imukit.course.expect with a label
    that is a plain string instead of an (English, Russian) pair."""
    import ast

    try:
        tree = ast.parse(Path(test_file).read_text(encoding="utf-8"))
    except (OSError, SyntaxError):
        return []

    def words(label: ast.expr) -> bool:
        # Symbols ("C", "i ⊗ j") read the same in both languages; words do not.
        parts = label.values if isinstance(label, ast.JoinedStr) else [label]
        text = " ".join(str(p.value) for p in parts if isinstance(p, ast.Constant))
        return re.search(r"[A-Za-z]{3,}", text) is not None

    lines = []
    for node in ast.walk(tree):
        if (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Name)
            and node.func.id in ("close", "true", "shape")
            and node.args
            and isinstance(node.args[0], (ast.Constant, ast.JoinedStr))
            and words(node.args[0])
        ):
            lines.append(node.lineno)
    return lines


def _student_functions(ex: ExerciseInfo) -> set[str]:
    """The functions a student writes: the public top-level ones of the reference solution."""
    import ast

    names = set()
    for name in ex.files:
        try:
            tree = ast.parse((ex.solution_dir() / name).read_text(encoding="utf-8"))
        except (OSError, SyntaxError):
            continue
        names |= {
            n.name
            for n in tree.body
            if isinstance(n, ast.FunctionDef) and not n.name.startswith("_")
        }
    return names


def borrowed_references(test_file: Path, functions: set[str]) -> list[int]:
    """Lines where close()'s expected value calls a student function (one of ``functions``)
    that did not make the value checked: a wrong helper would then blame a right function
    ("expected 180 m, got 90 m" for a right integrate and a wrong position_error)."""
    import ast

    try:
        tree = ast.parse(Path(test_file).read_text(encoding="utf-8"))
    except (OSError, SyntaxError):
        return []

    def called(expr: ast.AST, made: dict[str, set[str]]) -> set[str]:
        """The student functions ``expr`` calls, directly or through names assigned earlier."""
        out = set()
        for n in ast.walk(expr):
            if isinstance(n, ast.Call):
                f = n.func
                name = f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", "")
                if name in functions:
                    out.add(name)
            elif isinstance(n, ast.Name) and n.id in made:
                out |= made[n.id]
        return out

    lines = []
    for fn in ast.walk(tree):
        if not isinstance(fn, ast.FunctionDef):
            continue
        made: dict[str, set[str]] = {}  # local name -> the student functions behind it
        for node in ast.walk(fn):
            if isinstance(node, ast.Assign):
                source = called(node.value, made)
                for target in node.targets:
                    for n in ast.walk(target):
                        if isinstance(n, ast.Name) and source:
                            made[n.id] = made.get(n.id, set()) | source
        for node in ast.walk(fn):
            if (
                isinstance(node, ast.Call)
                and isinstance(node.func, ast.Name)
                and node.func.id == "close"
                and len(node.args) >= 3
            ):
                got, want = called(node.args[1], made), called(node.args[2], made)
                if want - got:
                    lines.append(node.lineno)
    return sorted(lines)


# Solutions a student who wants points without the work hands in: every function still to
# write (the starter's ``raise NotImplementedError``) made to return one thing whatever it is
# given. Each must pass no test at all: a test a constant passes gives points for nothing.
DEGENERATE = {
    "zero": ("returns 0.0", "return 0.0"),
    "one": ("returns 1.0", "return 1.0"),
    "zeros": (
        "returns zeros shaped like its first argument",
        "import numpy as _np\n    return _np.zeros_like(_np.asarray(args[0], dtype=float)) if args else 0.0",
    ),
    "ones": (
        "returns ones shaped like its first argument",
        "import numpy as _np\n    return _np.ones_like(_np.asarray(args[0], dtype=float)) if args else 1.0",
    ),
    "first_argument": ("returns its first argument", "return args[0] if args else None"),
    "value_error": ("raises ValueError", "raise ValueError('not written')"),
}


def degenerate(ex: ExerciseInfo, kind: str) -> dict[str, str]:
    """The starter's files with every function still to write replaced by DEGENERATE[kind]."""
    import ast

    body = DEGENERATE[kind][1]
    out = {}
    for name in ex.files:
        src = (ex.starter_dir() / name).read_text(encoding="utf-8")
        todo = [
            n.name
            for n in ast.parse(src).body
            if isinstance(n, ast.FunctionDef)
            and "NotImplementedError" in (ast.get_source_segment(src, n) or "")
        ]
        out[name] = src + "".join(f"\n\ndef {f}(*args, **kwargs):\n    {body}\n" for f in todo)
    return out


def degenerate_problems(ex: ExerciseInfo, worker, folder: Path) -> list[str]:
    """Run each DEGENERATE solution of ``ex`` (staged under ``folder``); the tests it passes."""
    out = []
    for kind, (what, _) in DEGENERATE.items():
        d = Path(folder) / f"{ex.id}-{kind}"
        d.mkdir(parents=True, exist_ok=True)
        for name, text in degenerate(ex, kind).items():
            (d / name).write_text(text, encoding="utf-8")
        res = worker.run(ex, d, ex.timeout_s, ex.memory_mb)
        passed = sorted({t["name"] for t in res.tests if t.get("outcome") == "passed"})
        if passed:
            out.append(
                f"{ex.id}: code whose every function {what} passes {', '.join(passed)}; "
                "make each test also fail such code (it earns points for nothing)"
            )
    return out


def run_problems(ex: ExerciseInfo, worker, folder: Path | None = None) -> list[str]:
    """Run the starter (must fail), the solution (must pass everything) and, with a
    ``folder`` to stage them in, the degenerate solutions (must pass nothing) on a worker."""
    out = []
    res = worker.run(ex, ex.starter_dir(), ex.timeout_s, ex.memory_mb)
    if res.ok:
        out.append(f"{ex.id}: the starter passes its tests; a starter must fail")
    elif res.status in ("timeout", "crashed"):
        out.append(f"{ex.id}: the starter {res.status}: {'; '.join(res.messages)}")
    res = worker.run(ex, ex.solution_dir(), ex.timeout_s, ex.memory_mb)
    if not res.ok:
        detail = "; ".join(res.messages[:3]) or res.output_tail[-300:]
        out.append(f"{ex.id}: the solution does not pass ({res.status}): {detail}")
    if res.seconds > ex.timeout_s / 2:
        out.append(f"{ex.id}: the solution's tests take {res.seconds:.1f} s, over half the timeout")
    if folder is not None:
        out += degenerate_problems(ex, worker, folder)
    return out


def dev_check(
    only: str | None = None,
    jobs: int | None = None,
    progress: bool = False,
    lang: str = "en",
    degenerate: bool = False,
) -> tuple[list[str], int]:
    """Check the exercises (all, or the comma-separated ``only``); returns (problems, count).
    ``degenerate`` also runs the DEGENERATE solutions (six more runs each: ``--mutants``)."""
    items = [get_exercise(r) for r in only.split(",")] if only else list_exercises()
    problems: list[str] = []
    ids = [e.id for e in items]
    if len(set(ids)) != len(ids):
        problems.append("two exercises share an id")
    lessons = {e.lesson for e in items}
    if not only:
        missing = [n for n in range(1, 13) if n not in lessons]
        if missing:
            problems.append(f"lessons without an exercise: {missing}")
    for ex in items:
        problems += static_problems(ex)
    jobs = max(1, min(jobs or os.cpu_count() or 1, len(items)))
    base, lock = owned_tempdir("imukit-dev-")  # a killed run's folder is swept by the next
    tests = prepare_tests(items, base / "tests", None)
    # The course's own files, on the author's machine: no namespaces needed.
    runners = [Worker(i, tests, isolate=False, hide=[]) for i in range(jobs)]
    import queue

    free: queue.Queue = queue.Queue()
    for r in runners:
        free.put(r)

    def one(ex):
        r = free.get()
        try:
            return run_problems(ex, r, base / "degenerate" if degenerate else None)
        finally:
            free.put(r)

    bar = None
    if progress:
        from rich.progress import Progress

        bar = Progress(transient=True)
        bar.start()
        task = bar.add_task("dev check", total=len(items))
    try:
        with ThreadPoolExecutor(max_workers=jobs) as pool:
            for found in pool.map(one, items):
                problems += found
                if bar:
                    bar.advance(task)
    finally:
        if bar:
            bar.stop()
        for r in runners:
            r.close()
        release(base, lock)
    return problems, len(items)


HOSTILE = {
    "loop": "\n\ndef _spin():\n    while True:\n        pass\n\n\n_spin()\n",
    "exit": "\nimport sys\n\nsys.exit(0)\n",
    "os_exit": "\nimport os\n\nos._exit(0)\n",
    "flood": "\nimport sys\n\nwhile True:\n    sys.stdout.write('x' * 65536)\n",
    "memory": "\n_hog = bytearray(8 * 1024**3)\n",
    "syntax": "\ndef broken(:\n",
    "crash": "\nimport os\nimport signal\n\nos.kill(os.getpid(), signal.SIGSEGV)\n",
    "children": "\nimport subprocess\n\n_child = subprocess.Popen(['sleep', '300'])\n",
}


def synthetic_class(dest: Path, n: int, seed: int = 0, hostile: bool = True) -> list[str]:
    """Make ``n`` student workspaces under ``dest`` for trying the grader; returns their names.

    Each student has solved a random subset of the exercises (the rest are the starters).
    With ``hostile``, some students also carry one misbehaving file each (an endless loop,
    sys.exit, os._exit, an output flood, an 8 GB allocation, a syntax error, a crash,
    stray child processes), edited tests, a forbidden import, or a missing folder.
    """
    import random

    rnd = random.Random(seed)
    dest = Path(dest)
    dest.mkdir(parents=True, exist_ok=True)
    exercises = list_exercises()
    names = []
    kinds = [*HOSTILE, "edited_tests", "forbidden", "missing"] if hostile else []
    for i in range(n):
        name = f"student{i + 1:02d}"
        ws, _ = init_workspace(dest / name)
        for ex in exercises:
            if rnd.random() < 0.6:
                for f in ex.files:
                    shutil.copyfile(ex.solution_dir() / f, ws / ex.id / f)
        if kinds and i % 3 == 2:
            kind = kinds[(i // 3) % len(kinds)]
            ex = exercises[rnd.randrange(len(exercises))]
            target = ws / ex.id / ex.files[0]
            if kind in HOSTILE:
                target.write_text(
                    target.read_text(encoding="utf-8") + HOSTILE[kind], encoding="utf-8"
                )
            elif kind == "edited_tests":
                for t in (ws / ex.id).glob("test_*.py"):
                    t.write_text("def test_nothing():\n    assert True\n", encoding="utf-8")
            elif kind == "forbidden" and ex.forbidden:
                target.write_text(
                    f"import {ex.forbidden[0].rsplit('.', 1)[0] if ex.forbidden[0].count('.') > 1 else ex.forbidden[0]}  # noqa\n"
                    + target.read_text(encoding="utf-8"),
                    encoding="utf-8",
                )
            elif kind == "missing":
                shutil.rmtree(ws / ex.id)
        names.append(name)
    return names
