"""The one private typer hook imukit uses (cli/faststart.py), pinned by pyproject's typer<0.30.

If a typer upgrade moves or renames it, this test fails instead of start-up silently slowing down.
"""

from __future__ import annotations

import importlib.metadata

import pytest


def _version(text: str) -> tuple[int, ...]:
    return tuple(int(p) for p in text.split(".")[:2])


def test_the_installed_typer_is_within_the_pin():
    assert (0, 12) <= _version(importlib.metadata.version("typer")) < (0, 30)


def test_the_hook_makes_plain_options_pass_through():
    coercion = pytest.importorskip("typer._coercion", reason="this typer coerces without pydantic")
    import typer.main

    from imukit.cli.app import app, register_commands
    from imukit.cli.faststart import skip_pydantic_for_plain_params

    register_commands(["lesson"])
    lesson = typer.main.get_command(app).commands["lesson"]
    ctx = lesson.context_class(lesson)
    params = lesson.get_params(ctx)
    plain = [p for p in params if getattr(p, "type_descriptor", None) is not None]
    plain = [p for p in plain if p.type_descriptor.annotation in (str, bool)]
    assert plain, "typer no longer gives parameters a type_descriptor; revisit cli/faststart.py"
    for p in plain:
        p._runtime_param = None
    skip_pydantic_for_plain_params(params)
    assert all(isinstance(p._runtime_param, coercion.PassThroughRuntimeParam) for p in plain)
