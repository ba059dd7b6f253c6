"""The exceptions imukit raises. The CLI turns each into one line and a non-zero exit.

Every message is one sentence: what is wrong and what to do instead. An error holds
its message as an ``imukit.i18n.Text`` (both languages); ``exc.message(lang)`` renders
it for the reader, and ``str(exc)`` is always the English one. ``ru=`` is shorthand::

    raise ImukitError(f"{path}: empty file", ru=f"{path}: пустой файл")
    raise ImukitError(Text("{n} poses; need 6", "поз: {n}; нужно 6", n=n))
"""

from __future__ import annotations

from imukit.i18n import Text


def _text(message: Text | str, ru: str | None) -> Text:
    if isinstance(message, Text):
        if ru is not None:
            raise TypeError("give the Russian inside the Text, not as ru=")
        return message
    return Text(str(message), ru)


class ImukitError(Exception):
    """Base of every error imukit raises on purpose."""

    def __init__(self, message: Text | str = "", *args, ru: str | None = None):
        self.text = _text(message, ru)
        super().__init__(self.text.render("en"), *args)

    def message(self, lang: str = "en") -> str:
        """The message in ``lang`` ("en" or "ru")."""
        return self.text.render(lang)

    def __str__(self) -> str:  # OSError's own __str__ would print the args tuple
        return self.text.render("en")


class DataFormatError(ImukitError, ValueError):
    """A file or an array is not what the data contract says (DESIGN.md, Recording CSV)."""

    def __init__(
        self,
        message: Text | str,
        path: object = None,
        line: int | None = None,
        ru: str | None = None,
    ):
        self.path = None if path is None else str(path)
        self.line = line
        text = _text(message, ru)
        if self.path is not None and line is not None:
            text = Text("{p}, line {n}: ", "{p}, строка {n}: ", p=self.path, n=line) + text
        elif self.path is not None:
            text = Text("{p}: ", p=self.path) + text
        super().__init__(text)


class CalibrationError(ImukitError, ValueError):
    """A calibration cannot be fitted or applied (too few poses, degenerate data, bad file)."""


class DeviceError(ImukitError, OSError):
    """A sensor or port is missing, answers wrongly, or went away."""


class AnalysisError(ImukitError, ValueError):
    """An analysis cannot run on this input (too short, constant, gaps, wrong channel)."""


class CourseError(ImukitError):
    """A lesson, exercise or workspace problem (unknown lesson, no workspace, ...)."""
