"""What the command modules share: the console, options, loading files, saving figures."""

from __future__ import annotations

import sys
from pathlib import Path

import typer

_run: dict[str, str] = {}  # the language of this run, once --lang is parsed


def _resolve_lang(value: str | None) -> str:
    """--lang, else the locale: resolved here once; the command and the error printer both use it."""
    from imukit.i18n import LANGS, Text, resolve_lang

    if value and value.lower() not in LANGS:
        from imukit.errors import ImukitError

        raise ImukitError(
            Text(
                "unknown language {lang!r}: use 'en' or 'ru'",
                "неизвестный язык {lang!r}: укажите 'en' или 'ru'",
                lang=value,
            )
        )
    _run["lang"] = resolve_lang(value)
    return _run["lang"]


def start_run() -> None:
    """Forget the language of a previous run in this process (tests call main() many times)."""
    _run.clear()


def run_lang() -> str:
    """The reader's language: the command's --lang once parsed, else the locale."""
    from imukit.i18n import detect_lang

    return _run.get("lang") or detect_lang()


LANG_OPTION = typer.Option(
    None,
    "--lang",
    callback=_resolve_lang,
    help="Language of text and figures: ru or en (default: from the locale).",
)


def console(stderr: bool = False):
    """A rich console (imported lazily; rich comes with typer)."""
    from rich.console import Console

    return Console(stderr=stderr, highlight=False)


def load_recording(path: Path):
    """Open a recording file, with the library's clear errors."""
    from imukit.recording import load

    return load(path)


def notice(message: str) -> None:
    """One line on stderr (e.g. 'no device found: using the simulator')."""
    sys.stderr.write(message + "\n")


def check_output_suffix(path: Path, allowed: tuple[str, ...]) -> None:
    """Refuse an output name we cannot write before doing any work."""
    from imukit.errors import ImukitError

    if not str(path).lower().endswith(allowed):
        raise ImukitError(
            f"{path}: the output must end with {' or '.join(allowed)}",
            ru=f"{path}: имя выходного файла должно оканчиваться на {' или '.join(allowed)}",
        )
