"""Figure helpers: a headless-safe backend, titles in the lesson's language, saving."""

from __future__ import annotations

import os
import sys
from pathlib import Path

from imukit.errors import ImukitError
from imukit.plots import style


def pyplot(headless: bool | None = None):
    """Import pyplot with a backend that never blocks when there is no screen."""
    import matplotlib

    if headless is None:
        headless = not has_display()
    if headless:
        matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    style.rc()
    return plt


def has_display() -> bool:
    """True when a window can be shown (a desktop, or DISPLAY/WAYLAND on Unix)."""
    if os.environ.get("MPLBACKEND", "").lower() == "agg":
        return False
    if sys.platform in ("win32", "darwin"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def finish(
    fig, save: str | os.PathLike | None, default_name: str = "figure.png", lang: str = "en"
) -> Path | None:
    """Give the figure the chosen look (imukit.plots.style), then save it to ``save``
    (.png, .svg or .pdf, at the chosen size and dpi), or show it when a screen exists.

    Headless without ``save``, it is written to ``default_name`` in the current
    folder, so a command never blocks and never silently draws nothing.
    Returns the path written, or None when a window was shown.
    """
    plt = pyplot()
    style.apply(fig, lang)
    if save is None and has_display():
        plt.show()
        return None
    path = Path(save if save is not None else default_name)
    if path.suffix.lower() not in (".png", ".svg", ".pdf"):
        raise ImukitError(
            f"{path}: save figures as .png, .svg or .pdf",
            ru=f"{path}: рисунок сохраняется в .png, .svg или .pdf",
        )
    try:
        fig.savefig(path, dpi=style.dpi())  # the exact --size: the layout keeps all inside
    except OSError as exc:
        raise ImukitError(
            f"{path}: cannot write the figure ({exc.strerror or exc}); choose another path",
            ru=f"{path}: не удалось записать рисунок ({exc.strerror or exc}); укажите другой путь",
        ) from None
    finally:
        plt.close(fig)
    return path
