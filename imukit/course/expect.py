"""Assertions for exercise tests whose messages a student can act on.

Each failure says what was checked, what was expected and what was obtained, with
units: ``altitude at 898.76 hPa: expected 1000 m ± 1 m, got 0 m``, in the student's
language (``$IMUKIT_LANG`` or the locale); a label may be an (English, Russian) pair.
"""

from __future__ import annotations

import numpy as np

from imukit.i18n import detect_lang

Label = str | tuple[str, str]


def _tr(en: str, ru: str) -> str:
    return ru if detect_lang() == "ru" else en


def _what(what: Label) -> str:
    """A label given as (English, Russian) in the student's language; a plain str as it is."""
    if isinstance(what, tuple):
        return _tr(*what)
    return what


# Unit symbols as Russian text writes them (ГОСТ 8.417); the rest (°, °C, LSB) stay as they are.
_RU_UNITS = {
    "m": "м",
    "s": "с",
    "Pa": "Па",
    "hPa": "гПа",
    "m/s": "м/с",
    "m/s²": "м/с²",
    "rad": "рад",
    "rad/s": "рад/с",
    "rad/s/°C": "рад/с/°C",
    "°/s": "°/с",
    "µT": "мкТл",
    "g": "g",
    "mg": "mg",
    "per °C": "на °C",
    "K": "К",
}


def _unit(unit: str) -> str:
    return _tr(unit, _RU_UNITS.get(unit, unit)) if unit else ""


def num(x: float, spec: str = ".6g") -> str:
    """A number as the student's language writes it: ``1.5`` in English, ``1,5`` in Russian."""
    text = format(float(x), spec)
    return _tr(text, text.replace(".", ","))


def _fmt(x: float) -> str:
    return num(x)


def close(what: Label, got, want, tol: float, unit: str = "", rel: bool = False) -> None:
    """Assert |got − want| ≤ tol (or tol·|want| when rel) for scalars or arrays of one shape.

    ``what`` names the check, as a str or as an (English, Russian) pair.
    """
    what = _what(what)
    u = f" {_unit(unit)}" if unit else ""
    try:
        g = np.asarray(got, dtype=float)
    except (TypeError, ValueError):
        raise AssertionError(
            _tr(
                f"{what}: expected a number or an array of numbers, got {type(got).__name__}",
                f"{what}: ожидалось число или массив чисел, получено {type(got).__name__}",
            )
        ) from None
    w = np.asarray(want, dtype=float)
    if g.shape != w.shape:
        if g.size == w.size and g.size == 1:
            g = g.reshape(w.shape)
        else:
            raise AssertionError(
                _tr(
                    f"{what}: expected an array of shape {w.shape}, got shape {g.shape}",
                    f"{what}: ожидался массив формы {w.shape}, получена форма {g.shape}",
                )
            )
    if not np.all(np.isfinite(g)):
        raise AssertionError(
            _tr(
                f"{what}: the result holds NaN or infinity",
                f"{what}: в результате есть NaN или бесконечность",
            )
        )
    bound = tol * np.abs(w) if rel else np.full(w.shape, float(tol))
    err = np.abs(g - w)
    bad = err > bound
    if np.any(bad):
        i = int(np.argmax(np.where(bad, err - bound, -np.inf)))
        gi, wi, bi = g.ravel()[i], w.ravel()[i], bound.ravel()[i]
        idx = tuple(int(k) for k in np.unravel_index(i, w.shape))
        el, nbad = idx[0] if len(idx) == 1 else idx, int(bad.sum())
        where = (
            _tr(
                f" (element {el}; {nbad} of {w.size} wrong)",
                f" (элемент {el}; неверно {nbad} из {w.size})",
            )
            if w.ndim
            else ""
        )
        raise AssertionError(
            _tr(
                f"{what}{where}: expected {_fmt(wi)}{u} ± {_fmt(bi)}{u}, got {_fmt(gi)}{u}",
                f"{what}{where}: ожидалось {_fmt(wi)}{u} ± {_fmt(bi)}{u}, получено {_fmt(gi)}{u}",
            )
        )


def shape(what: Label, got, want_shape: tuple) -> None:
    """Assert the result has the shape the docstring promises."""
    s = tuple(np.shape(got))
    if s != tuple(want_shape):
        raise AssertionError(
            _tr(
                f"{_what(what)}: expected shape {tuple(want_shape)}, got {s}",
                f"{_what(what)}: ожидалась форма {tuple(want_shape)}, получена {s}",
            )
        )


def true(what: Label, condition: bool, detail: Label = "") -> None:
    """Assert a condition, with the reason (each a str or an (English, Russian) pair)."""
    if not condition:
        detail = _what(detail)
        raise AssertionError(f"{_what(what)}{': ' + detail if detail else ''}")
