"""The input layer: every command that reads a recording calls :func:`load`.

- ``columns``  what a header cell means (quantity, axis, unit): the one table of names.
- ``dialect``  how a CSV was written (encoding, separator, decimal mark, quotes, comments).
- ``timebase`` the one sample-rate policy, time-stamp repair, gaps and segments.
- ``reader``   ``load(path) -> Recording`` for imukit CSV/CSV.gz/NPZ and CSVs from other tools.

The package imports nothing heavy until ``load`` is used (``imukit --help`` stays fast).
"""

from __future__ import annotations


def __getattr__(name: str):
    if name in ("load", "read_csv", "even_time", "choose_segment"):
        # numpy with the reader, on first use: `import imukit.io` stays light
        from imukit.io import reader

        return getattr(reader, name)
    raise AttributeError(name)
