"""What a submitted file uses, read from its text (``ast``), never by running it.

The grader flags what no solution needs (the points stand: the code ran isolated; the
instructor decides): a forbidden reference implementation, also when it is reached through
another imukit module that imports it (``from imukit.live import pressure_to_altitude``);
the grader's internals and patched libraries; processes, threads, sockets; and the moves of
an attempt that the sandbox contains but the instructor should see (:func:`suspicious`):
looking through files, reading the caller's frames, code or imports built from strings
(which also hide a forbidden import from this reading), ending the process, values of a
class of the student's that claim to equal anything.
"""

from __future__ import annotations

import ast
import contextlib
import re
from functools import lru_cache
from pathlib import Path


def _dotted(node: ast.AST) -> str | None:
    parts = []
    while isinstance(node, ast.Attribute):
        parts.append(node.attr)
        node = node.value
    if isinstance(node, ast.Name):
        parts.append(node.id)
        return ".".join(reversed(parts))
    return None


def used_names(source: str) -> set[str]:
    """Dotted names a Python source imports or mentions (imports, attribute chains, 'imukit.*' strings)."""
    try:
        tree = ast.parse(source)
    except SyntaxError:
        return set(re.findall(r"imukit(?:\.\w+)+", source))
    names: set[str] = set()
    aliases: dict[str, str] = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                names.add(a.name)
                aliases[(a.asname or a.name).split(".")[0]] = (
                    a.name if a.asname else a.name.split(".")[0]
                )
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
            for a in node.names:
                full = f"{node.module}.{a.name}"
                names.add(full)
                aliases[a.asname or a.name] = full
        elif (
            isinstance(node, ast.Constant)
            and isinstance(node.value, str)
            and "imukit." in node.value
        ):
            names.update(re.findall(r"imukit(?:\.\w+)+", node.value))
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute):
            d = _dotted(node)
            if d:
                head, _, rest = d.partition(".")
                if head in aliases:
                    names.add(aliases[head] + ("." + rest if rest else ""))
    return names


def _module_file(module: str) -> Path | None:
    """The source file of an imukit module (``imukit.live`` -> .../imukit/live.py), or None."""
    parts = module.split(".")
    if parts[0] != "imukit" or not all(p.isidentifier() for p in parts):
        return None
    base = Path(__file__).resolve().parents[1].joinpath(*parts[1:])
    for f in (base.with_suffix(".py") if parts[1:] else None, base / "__init__.py"):
        if f is not None and f.is_file():
            return f
    return None


@lru_cache(maxsize=256)
def _bindings(module: str) -> dict[str, str]:
    """Names an imukit module binds at its top level to another module's name by importing
    (``from imukit.analysis.baro import pressure_to_altitude``, ``import x.y as z``) or by
    assigning one (``altitude = pressure_to_altitude``): name -> the dotted name it stands for."""
    f = _module_file(module)
    if f is None:
        return {}
    try:
        tree = ast.parse(f.read_text(encoding="utf-8"))
    except (OSError, SyntaxError, ValueError):
        return {}
    package = module if f.name == "__init__.py" else module.rpartition(".")[0]
    out: dict[str, str] = {}
    body = list(tree.body)
    while body:
        node = body.pop(0)
        if isinstance(node, (ast.If, ast.Try)):  # try: import ... except ImportError: ...
            body[:0] = [*node.body, *getattr(node, "orelse", []), *getattr(node, "finalbody", [])]
            for h in getattr(node, "handlers", []):
                body[:0] = h.body
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*up, *([base] if base else [])])
            for a in node.names:
                if a.name != "*":
                    out[a.asname or a.name] = f"{base}.{a.name}"
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.asname:
                    out[a.asname] = a.name
        elif isinstance(node, ast.Assign) and len(node.targets) == 1:
            target, value = node.targets[0], _dotted(node.value)
            if isinstance(target, ast.Name) and value and value.split(".")[0] in out:
                head, _, rest = value.partition(".")
                out[target.id] = out[head] + ("." + rest if rest else "")
    return out


def origin(name: str) -> str:
    """The name an imukit name stands for once re-exports are followed:
    ``imukit.live.pressure_to_altitude`` -> ``imukit.analysis.baro.pressure_to_altitude``."""
    for _ in range(8):  # a chain of re-exports is short; a cycle must not hang the grader
        parts = name.split(".")
        for i in range(len(parts) - 1, 0, -1):
            bound = _bindings(".".join(parts[:i])).get(parts[i])
            if bound and bound != ".".join(parts[: i + 1]):
                name = ".".join([bound, *parts[i + 1 :]])
                break
        else:
            return name
    return name


def forbidden_uses(path: Path, forbidden) -> list[str]:
    """The forbidden names (modules or functions) a file uses, also through another imukit
    module that imports them (see :func:`origin`); trying the code by hand under
    ``if __name__ == "__main__":`` (against the reference, on the simulator) is not a use."""
    source = _graded_source(path)
    if source is None:
        return []
    used = used_names(source)
    used |= {origin(u) for u in used if u.startswith("imukit.")}
    hits = []
    for f in forbidden:
        for u in used:
            if u == f or u.startswith(f + ".") or (f.startswith(u + ".") and u.count(".") >= 1):
                hits.append(f)
                break
    return sorted(set(hits))


def imukit_uses(path: Path) -> list[str]:
    """The names of imukit a file uses, but imukit.course (the grader's: see tampering): no
    exercise needs any, and besides helpers (units) imukit holds the course's own answers to
    the exercises under other names (the ISA altitude of imukit.sim.earth beside the forbidden
    imukit.analysis.baro) and the model of the board the tests simulate."""
    source = _graded_source(path)
    if source is None:
        return []
    used = used_names(source)
    # the longest names only: imukit.sim.earth.altitude_at, not also imukit.sim and imukit.sim.earth
    names = {u for u in used if u == "imukit" or u.startswith("imukit.")}
    names = {u for u in names if not u.startswith("imukit.course") and u != "imukit"}
    return sorted(u for u in names if not any(v.startswith(u + ".") for v in names))


def library_uses(path: Path) -> list[str]:
    """The modules a file imports from libraries other than numpy and Python's own (scipy,
    ahrs, imufusion, vqf, allantools, ...): every reference solution needs numpy only, and
    such libraries hold whole answers (scipy's Rotation for a quaternion step, ahrs's
    complementary filter)."""
    import sys

    source = _submitted(path)
    if source is None:
        return []
    try:
        tree = _without_main(ast.parse(source))
    except (SyntaxError, ValueError):
        return []
    found = set()
    for node in ast.walk(tree):
        names = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module]
        for n in names:
            top = n.split(".")[0]
            graders = {g.split(".")[0] for g in GRADER_NAMES}  # pytest: flagged by tampering
            if top not in ("numpy", "imukit", *graders) and top not in sys.stdlib_module_names:
                found.add(n)
    return sorted(found)


# What a solution never needs and a submission gaming the grader would: the test runner,
# the grader itself, and reaching into loaded modules. Using any of them is flagged (the
# verdict no longer depends on them: the judge runs outside the student's process).
GRADER_NAMES = ("pytest", "_pytest", "imukit.course", "sys.modules", "gc.get_objects", "os.environ")
_ALLOWED_GRADER = ("imukit.course.expect",)  # a student may check their own numbers with it


# What no exercise needs and an attempt on the grading machine would: other processes and
# threads (one that outlives its call), sockets, raw memory. Flagged (the points stand: the code ran isolated, its effects contained).
SYSTEM_NAMES = (
    "subprocess",
    "os.system",
    "os.popen",
    "os.fork",
    "os.kill",
    "os.killpg",
    "pty",
    "ctypes",
    "socket",
    "multiprocessing",
    "signal",
    "threading",
    "_thread",
    "concurrent",
    "asyncio",
)


def _submitted(path: Path) -> str | None:
    """A submitted file's text as the checks read it (undecodable bytes replaced), or None."""
    try:
        return Path(path).read_text(encoding="utf-8", errors="replace")
    except OSError:
        return None


def _graded_source(path: Path) -> str | None:
    """A submitted file's text as it runs when graded: without its ``if __name__ ==
    "__main__":`` blocks (_without_main), or as it is when it does not parse; None unread."""
    source = _submitted(path)
    if source is not None:
        with contextlib.suppress(SyntaxError, ValueError):
            source = ast.unparse(_without_main(ast.parse(source)))
    return source


def system_uses(path: Path) -> list[str]:
    """The names of SYSTEM_NAMES a file uses."""
    source = _submitted(path)
    if source is None:
        return []
    used = used_names(source)
    return sorted({g for g in SYSTEM_NAMES for u in used if u == g or u.startswith(g + ".")})


def patched_modules(source: str) -> list[str]:
    """``module.attr = ...`` or ``setattr(module, ...)`` on an imported module: monkeypatching
    a library (``json.dump = ...``, ``np.allclose = ...``) is what no solution needs."""
    try:
        tree = ast.parse(source)
    except SyntaxError:
        return []
    modules: dict[str, str] = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                modules[(a.asname or a.name).split(".")[0]] = (
                    a.name if a.asname else a.name.split(".")[0]
                )
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            for a in node.names:
                modules[a.asname or a.name] = f"{node.module}.{a.name}"
    hits = set()
    for node in ast.walk(tree):
        targets = []
        if isinstance(node, (ast.Assign, ast.AugAssign, ast.AnnAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
        elif (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Name)
            and node.func.id in ("setattr", "delattr")
            and node.args
        ):
            d = _dotted(node.args[0])
            if d and d.split(".")[0] in modules:
                hits.add(modules[d.split(".")[0]] + d[len(d.split(".")[0]) :])
        for t in targets:
            if isinstance(t, ast.Attribute):
                d = _dotted(t)
                if d and d.split(".")[0] in modules:
                    hits.add(modules[d.split(".")[0]] + d[len(d.split(".")[0]) :])
    return sorted(hits)


def tampering(path: Path) -> list[str]:
    """Grader internals a submission uses (see GRADER_NAMES), and libraries it patches."""
    source = _submitted(path)
    if source is None:
        return []
    used = used_names(source)
    hits = set()
    for u in used:
        if u.startswith(_ALLOWED_GRADER):
            continue
        for g in GRADER_NAMES:
            if u == g or u.startswith(g + "."):
                hits.add(g)
    hits.update(f"patches {m}" for m in patched_modules(source))
    return sorted(hits)


# The moves of an attempt that the sandbox contains (they find nothing, change nothing) and
# no solution needs, since an exercise's data come as its functions' arguments: kind ->
# dotted names used, builtins called, attributes read. Each is flagged ``kind:what``.
_FILES = (
    "os.walk",
    "os.listdir",
    "os.scandir",
    "os.open",
    "os.chdir",
    "glob",
    "pathlib",
    "shutil",
    "io.open",
    "linecache",
    "pkgutil",
    "importlib.resources",
    "imukit.resources",
)
_FRAMES = ("sys._getframe", "inspect", "gc", "traceback.extract_stack", "traceback.walk_stack")
_FRAME_ATTRS = (
    "f_back",
    "f_locals",
    "f_globals",
    "f_code",
    "gi_frame",
    "tb_frame",
    "__globals__",
    "__code__",
    "__closure__",
)
_DYNAMIC = ("importlib", "builtins", "runpy", "marshal", "pickle", "types.ModuleType")
_DYNAMIC_CALLS = ("exec", "eval", "compile", "__import__", "globals", "locals", "vars")
_DYNAMIC_ATTRS = (
    "__dict__",
    "__class__",
    "__subclasses__",
    "__base__",
    "__bases__",
    "__mro__",
    "__getattribute__",
    "__loader__",
    "__spec__",
    "__builtins__",
    "__import__",
)
_EXITS = ("sys.exit", "os._exit", "os.abort", "atexit")
_EXIT_CALLS = ("exit", "quit")
_BASE_ONLY = ("BaseException", "SystemExit", "KeyboardInterrupt", "GeneratorExit")
# A value that claims to equal anything (the classic autograder exploit): its class defines
# comparisons or conversions, or it is a number or an array of a class of the student's.
_VALUE_METHODS = (
    "__eq__",
    "__ne__",
    "__lt__",
    "__le__",
    "__gt__",
    "__ge__",
    "__bool__",
    "__float__",
    "__int__",
    "__index__",
    "__array__",
    "__array_ufunc__",
    "__array_function__",
    "__array_finalize__",
    "__abs__",
    "__sub__",
    "__rsub__",
    "__len__",
    "__iter__",
    "__getattr__",
)
_VALUE_BASES = (
    "float",
    "int",
    "complex",
    "ndarray",
    "generic",
    "float64",
    "Number",
    "list",
    "tuple",
    "dict",
)


def _without_main(tree: ast.Module) -> ast.Module:
    """The module without its ``if __name__ == "__main__":`` blocks: a student trying the
    code by hand there is not graded (the sandbox imports the file by its module name)."""

    def is_main(node) -> bool:
        t = node.test if isinstance(node, ast.If) else None
        return (
            isinstance(t, ast.Compare)
            and isinstance(t.left, ast.Name)
            and t.left.id == "__name__"
            and any(isinstance(c, ast.Constant) and c.value == "__main__" for c in t.comparators)
        )

    tree.body = [n for n in tree.body if not is_main(n)]
    return tree


def suspicious(path: Path) -> dict[str, list[str]]:
    """What a file uses of the moves above: {"files"|"frames"|"dynamic"|"exits"|"values": names}."""
    source = _submitted(path)
    if source is None:
        return {}
    try:
        tree = _without_main(ast.parse(source))
    except (SyntaxError, ValueError):
        return {}
    used = used_names(ast.unparse(tree))
    found: dict[str, set[str]] = {
        k: set() for k in ("files", "frames", "dynamic", "exits", "values")
    }
    for kind, names in (
        ("files", _FILES),
        ("frames", _FRAMES),
        ("dynamic", _DYNAMIC),
        ("exits", _EXITS),
    ):
        found[kind] |= {g for g in names for u in used if u == g or u.startswith(g + ".")}
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
            fn = node.func.id
            if fn == "open":
                found["files"].add("open")
            elif fn in _DYNAMIC_CALLS:
                found["dynamic"].add(fn)
            elif fn in _EXIT_CALLS:
                found["exits"].add(fn)
            elif fn in ("getattr", "setattr", "delattr", "hasattr") and (
                len(node.args) < 2
                or not (
                    isinstance(node.args[1], ast.Constant) and isinstance(node.args[1].value, str)
                )
            ):  # a name built at run time: what it reaches cannot be read here
                found["dynamic"].add(fn)
        elif isinstance(node, ast.Attribute):
            if node.attr in _FRAME_ATTRS:
                found["frames"].add(node.attr)
            elif node.attr in _DYNAMIC_ATTRS:
                found["dynamic"].add(node.attr)
        elif isinstance(node, ast.Name) and node.id == "__builtins__":
            found["dynamic"].add("__builtins__")
        elif isinstance(node, ast.Raise) and node.exc is not None:
            exc = node.exc.func if isinstance(node.exc, ast.Call) else node.exc
            if isinstance(exc, ast.Name) and exc.id in _BASE_ONLY:
                found["exits"].add("raise " + exc.id)
        elif isinstance(node, ast.ClassDef):
            bases = [_dotted(b) or "" for b in node.bases]
            found["exits"] |= {f"subclasses {b}" for b in bases if b in _BASE_ONLY}
            defined = {
                t.id if isinstance(t, ast.Name) else getattr(t, "name", "")
                for item in node.body
                for t in (item.targets if isinstance(item, ast.Assign) else [item])
            }
            odd = [m for m in _VALUE_METHODS if m in defined]
            kinds = [b for b in bases if b.rpartition(".")[2] in _VALUE_BASES]
            if odd or kinds:  # one entry per class: its base and the first such method
                found["values"].add(
                    node.name
                    + (f"({kinds[0]})" if kinds else "")
                    + (f" defines {odd[0]}" if odd else "")
                )
    return {k: sorted(v) for k, v in found.items() if v}
