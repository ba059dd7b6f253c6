"""Where the course material is: inside the wheel, or beside the package in a checkout."""

from __future__ import annotations

from pathlib import Path

from imukit.errors import ImukitError

_PACKAGE = Path(__file__).resolve().parent


def data_dir(name: str) -> Path:
    """Return the folder ``lessons``, ``exercises`` or ``datasets``.

    A wheel carries them as ``imukit/_data/<name>``; an editable install or a
    plain checkout has them at the top of the repository.
    """
    inside = _PACKAGE / "_data" / name
    if inside.is_dir():
        return inside
    beside = _PACKAGE.parent / name
    if beside.is_dir():
        return beside

    raise ImukitError(f"the {name}/ folder is missing from this installation; reinstall imukit")
