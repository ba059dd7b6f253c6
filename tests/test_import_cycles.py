"""No import cycles among imukit's modules, counting the imports written inside functions.

Every module is parsed with ``ast`` (not imported), so a cycle hidden in a function body counts
as much as one at the top (docs/DESIGN.md, "Layers").
"""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "imukit"

# Cycles being removed by their owners' work in progress; this list only shrinks and is empty
# when they land. A cycle not listed here fails the test.
KNOWN_CYCLES: set[frozenset[str]] = set()


def modules() -> dict[str, Path]:
    """Module name -> file, for every .py file of the package."""
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


def imports_of(name: str, path: Path, known: dict[str, Path]) -> set[str]:
    """The imukit modules that module ``name`` imports anywhere in its text."""

    def module_of(dotted: str) -> str | None:
        while dotted and dotted not in known:
            dotted = dotted.rpartition(".")[0]
        return dotted or None

    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(up + ([base] if base else []))
            # ``from imukit.calib import model`` imports the module imukit.calib.model
            targets = [
                f"{base}.{a.name}" if f"{base}.{a.name}" in known else base for a in node.names
            ]
        else:
            continue
        for target in targets:
            if target == "imukit" or target.startswith("imukit."):
                module = module_of(target)
                if module and module != name:
                    found.add(module)
    return found


def import_graph() -> dict[str, set[str]]:
    known = modules()
    return {name: imports_of(name, path, known) for name, path in known.items()}


def cycles(graph: dict[str, set[str]]) -> list[frozenset[str]]:
    """The strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[frozenset[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = set()
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.add(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(frozenset(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_the_finder_sees_a_cycle_inside_a_function(tmp_path):
    pkg = tmp_path / "imukit"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text("from imukit import b\n")
    (pkg / "b.py").write_text("def f():\n    from imukit.a import x\n    from . import c\n")
    (pkg / "c.py").write_text("import numpy\n")
    known = {"imukit": pkg / "__init__.py", **{f"imukit.{m}": pkg / f"{m}.py" for m in "abc"}}
    graph = {name: imports_of(name, path, known) for name, path in known.items()}
    assert graph["imukit.b"] == {"imukit.a", "imukit.c"}
    assert cycles(graph) == [frozenset({"imukit.a", "imukit.b"})]


def test_no_import_cycles():
    found = set(cycles(import_graph()))
    new = found - KNOWN_CYCLES
    assert not new, "import cycles: " + "; ".join(" <-> ".join(sorted(c)) for c in new)


def lazy_own_imports(path: Path) -> list[tuple[int, str]]:
    """(line, text) of each import of an imukit module inside a function with no comment
    saying why (a comment on the line above or at its end)."""
    text = path.read_text(encoding="utf-8")
    lines = text.splitlines()
    found = []

    def visit(node: ast.AST, in_function: bool) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                visit(child, True)
            elif isinstance(child, (ast.Import, ast.ImportFrom)) and in_function:
                if isinstance(child, ast.Import):
                    names = [a.name for a in child.names]
                else:
                    names = ["." if child.level else (child.module or "")]
                own = any(n == "imukit" or n.startswith(("imukit.", ".")) for n in names)
                line = lines[child.lineno - 1]
                said = "#" in line or lines[child.lineno - 2].strip().startswith("#")
                if own and not said:
                    found.append((child.lineno, line.strip()))
            else:
                visit(child, in_function)

    visit(ast.parse(text, str(path)), False)
    return found


def test_own_modules_are_imported_inside_functions_only_in_the_cli_or_with_a_reason():
    """The CLI imports the library when a command runs (start-up of `imukit --help` and the
    text commands); anywhere else an import inside a function hides the layering, so it is
    at the top unless a comment says why not (docs/DESIGN.md, "Layers")."""
    bare = [
        f"{path.relative_to(PACKAGE.parent)}:{line}: {text}"
        for name, path in modules().items()
        if not name.startswith("imukit.cli")
        for line, text in lazy_own_imports(path)
    ]
    assert not bare, "move to the top, or say why not in a comment:\n" + "\n".join(bare)


def test_the_lazy_import_finder_accepts_only_a_stated_reason(tmp_path):
    f = tmp_path / "m.py"
    f.write_text(
        "def f():\n    from imukit import a\n"
        "def g():\n    # numpy, on first use\n    from imukit import b\n"
        "def h():\n    from . import c  # optional\n    import json\n"
    )
    assert lazy_own_imports(f) == [(2, "from imukit import a")]
